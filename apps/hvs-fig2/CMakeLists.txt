find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs) # the PNG images encoded in memory (cv::imencode)
add_executable(hvs-fig2 main.cpp)
target_link_libraries(hvs-fig2 PRIVATE halleyvs::halleyvs CLI11::CLI11 Threads::Threads halleyvs_warnings opencv_core
                                       opencv_imgcodecs)
# The plot script: installed next to the data (share/halleyvs), found relative to the executable; from the
# build tree, the source copy.
target_compile_definitions(hvs-fig2 PRIVATE HVS_SOURCE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_fig2.py"
                                            HVS_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")
install(TARGETS hvs-fig2 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_fig2.py DESTINATION ${CMAKE_INSTALL_DATADIR}/halleyvs)
