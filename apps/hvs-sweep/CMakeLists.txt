find_package(Threads REQUIRED)
add_executable(hvs-sweep main.cpp)
target_link_libraries(hvs-sweep PRIVATE halleyvs::halleyvs CLI11::CLI11 Threads::Threads halleyvs_warnings)
# The plot script: installed next to the data (share/halleyvs), found relative to the executable; from the
# build tree, the source copy.
target_compile_definitions(hvs-sweep PRIVATE HVS_SOURCE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep.py"
                                             HVS_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")
install(TARGETS hvs-sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/halleyvs)
# The Slurm workflow (submit.sh, the array and merge batch scripts), installed as they are.
install(PROGRAMS slurm/submit.sh slurm/sweep-array.sbatch slurm/sweep-merge.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/halleyvs/slurm)
