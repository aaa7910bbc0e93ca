add_executable(hvs-servo main.cpp)
target_link_libraries(hvs-servo PRIVATE halleyvs::halleyvs CLI11::CLI11 halleyvs_warnings)
install(TARGETS hvs-servo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
