configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${PROJECT_BINARY_DIR}/include/halleyvs/version.h @ONLY)

# Keep one source per line; each part of the library adds its own lines.
add_library(halleyvs
  point_features.cpp
  feature_stack.cpp
  linalg.cpp
  control_law.cpp
  laws/law_common.cpp
  laws/law_d.cpp
  laws/law_c.cpp
  laws/law_m.cpp
  laws/law_gradient.cpp
  laws/law_newton.cpp
  laws/halley_k.cpp
  laws/halley_kstar.cpp
  laws/halley_ki.cpp
  laws/damped_dls.cpp
  laws/damped_lm.cpp
  laws/damped_kdls.cpp
  laws/damped_kidls.cpp
  ellipse_fit.cpp
  numerical_features.cpp
  pose_estimator.cpp
  controllers/reach.cpp
  controllers/controllers.cpp
  information_bound.cpp
  teach_by_showing.cpp
  scenario.cpp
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
  loop/run_recorder.cpp
  loop/trajectory_metrics.cpp
  simulation.cpp
  sweep.cpp
  servo.cpp
)
add_library(halleyvs::halleyvs ALIAS halleyvs)

target_include_directories(halleyvs PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(halleyvs SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(halleyvs
  PUBLIC ${VISP_LIBRARIES}
  PRIVATE Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json $<BUILD_INTERFACE:halleyvs_warnings>)
target_compile_features(halleyvs PUBLIC cxx_std_17)
set_target_properties(halleyvs PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME halleyvs)
