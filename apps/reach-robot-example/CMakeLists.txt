# Reach in a user's loop on rendered frames, hvs::DotTracker and a vpRobot; linked with halleyvs::core alone, as a robot is.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs) # --save-frames: the PNG frames encoded in memory (cv::imencode)
add_executable(hvs-reach-robot-example main.cpp)
target_link_libraries(hvs-reach-robot-example PRIVATE halleyvs::core CLI11::CLI11 ${OpenCV_LIBS} halleyvs_warnings)
install(TARGETS hvs-reach-robot-example RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
