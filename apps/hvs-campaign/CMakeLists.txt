find_package(Threads REQUIRED)
add_executable(hvs-campaign main.cpp)
target_link_libraries(hvs-campaign PRIVATE halleyvs::halleyvs CLI11::CLI11 Threads::Threads halleyvs_warnings)
# The plot script: installed next to the data (share/halleyvs), found relative to the executable; from the
# build tree, the source copy.
target_compile_definitions(hvs-campaign PRIVATE HVS_SOURCE_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_campaign.py"
                                                HVS_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")
install(TARGETS hvs-campaign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_campaign.py DESTINATION ${CMAKE_INSTALL_DATADIR}/halleyvs)
# Regenerates data/lab-envelope.schema.json from the key table (a test compares it).
add_custom_target(envelope-schema
  COMMAND hvs-campaign schema ${PROJECT_SOURCE_DIR}/data/lab-envelope.schema.json
  COMMENT "Writing data/lab-envelope.schema.json from the table of scenario keys")
# The Slurm job array and its merge job, installed as they are.
install(PROGRAMS slurm/campaign-array.sbatch slurm/campaign-merge.sbatch DESTINATION ${CMAKE_INSTALL_DATADIR}/halleyvs/slurm)
