configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${PROJECT_BINARY_DIR}/include/halleyvs/version.h @ONLY)

# Two libraries, as ViSP keeps visp_vs apart from visp_robot: halleyvs::core is what a robot loop links (features,
# laws, hvs::Servo, hvs::ReachTask, the pose filter, the bound); halleyvs::simulation is the simulated experiment
# (scenario files, targets, sensors, renderer, robot, runServo, sweep) and links the core, never the other way.
add_subdirectory(core)
add_subdirectory(simulation)

# Both, under the name today's consumers link.
add_library(halleyvs INTERFACE)
add_library(halleyvs::halleyvs ALIAS halleyvs)
target_link_libraries(halleyvs INTERFACE halleyvs_core halleyvs_simulation)
set_target_properties(halleyvs PROPERTIES EXPORT_NAME halleyvs)
