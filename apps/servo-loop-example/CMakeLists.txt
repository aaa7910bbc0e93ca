add_executable(hvs-servo-loop-example main.cpp)
target_link_libraries(hvs-servo-loop-example PRIVATE halleyvs::halleyvs CLI11::CLI11 halleyvs_warnings)
install(TARGETS hvs-servo-loop-example RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
