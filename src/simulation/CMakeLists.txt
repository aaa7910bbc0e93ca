# halleyvs::simulation: the simulated experiment of the paper, on the core. Keep one source per line.
add_library(halleyvs_simulation
  scenario.cpp
  scenario_keys.cpp
  scenario_json.cpp
  scenario_reference.cpp
  controllers/reach.cpp
  controllers/task_view.cpp
  controllers/goal_teaching.cpp
  controllers/controllers.cpp
  targets/target.cpp
  targets/point_target.cpp
  targets/circle_target.cpp
  sensors/sensor.cpp
  sensors/noisy_projection_sensor.cpp
  sensors/gaussian_point_sensor.cpp
  sensors/contour_ellipse_sensor.cpp
  sensors/dot_renderer.cpp
  sensors/image_dot_sensor.cpp
  loop/depth_source.cpp
  loop/robot.cpp
  loop/run_status.cpp
  loop/run_recorder.cpp
  loop/trajectory_metrics.cpp
  simulation.cpp
  sweep.cpp
  campaign.cpp
)
add_library(halleyvs::simulation ALIAS halleyvs_simulation)

target_link_libraries(halleyvs_simulation
  PUBLIC halleyvs_core
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json $<BUILD_INTERFACE:halleyvs_warnings>)
set_target_properties(halleyvs_simulation PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME simulation)
