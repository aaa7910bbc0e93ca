# halleyvs::core: what a robot loop links. It needs ViSP, Eigen and OpenCV (cv::solveP3P), never nlohmann-json nor
# anything of the simulation. Keep one source per line; each part adds its own lines.
add_library(halleyvs_core
  format_number.cpp
  io/output_file.cpp
  io/input_file.cpp
  features/point_features.cpp
  features/feature_stack.cpp
  features/numerical_features.cpp
  features/circle_image.cpp
  features/ellipse_fit.cpp
  laws/linalg.cpp
  laws/control_law.cpp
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
  pose/pose_estimator.cpp
  pose/information_bound.cpp
  pose/teach_by_showing.cpp
  pose/goal_prediction.cpp
  pose/spd_inverse.cpp
  pose/taught_goal.cpp
  robot/velocity_loop.cpp
  robot/declared_dynamics.cpp
  tasks/reach_task.cpp
  tasks/servo.cpp
  tasks/waypoint_plan.cpp
  tracking/dot_tracker.cpp
  tracking/edge_centroid.cpp
  tracking/gray_level_centroid.cpp
)
add_library(halleyvs::core ALIAS halleyvs_core)

target_include_directories(halleyvs_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(halleyvs_core SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(halleyvs_core
  PUBLIC ${VISP_LIBRARIES}
  PRIVATE Eigen3::Eigen ${OpenCV_LIBS} $<BUILD_INTERFACE:halleyvs_warnings>)
target_compile_features(halleyvs_core PUBLIC cxx_std_17)
set_target_properties(halleyvs_core PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME core)
