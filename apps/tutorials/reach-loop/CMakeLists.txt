# The tutorial's loop (docs/tutorial-reach-loop.md): linked with halleyvs::core alone, as a robot's program is.
add_executable(hvs-tutorial-reach-loop main.cpp)
target_link_libraries(hvs-tutorial-reach-loop PRIVATE halleyvs::core halleyvs_warnings)
install(TARGETS hvs-tutorial-reach-loop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
