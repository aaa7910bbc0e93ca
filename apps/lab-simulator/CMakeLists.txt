# The lab simulator: Reach on rendered frames, hvs::DotTracker and a vpRobot, with a lab's imperfections as options;
# linked with halleyvs::core alone, as a robot is.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs) # --save-frames: the PNG frames encoded in memory (cv::imencode)
add_executable(hvs-lab-simulator main.cpp)
target_link_libraries(hvs-lab-simulator PRIVATE halleyvs::core CLI11::CLI11 ${OpenCV_LIBS} halleyvs_warnings)
install(TARGETS hvs-lab-simulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
