# The studies: experiments that print the tables of docs/ (not tests, not installed). Each header says what it
# measures and how to run it; the commands in docs/ run them from build/apps/studies/. pose_study and sstar_study share
# their harnesses (pose_harness.h, teach_fit.h) with the tests that check them, in tests/.
function(halleyvs_add_study name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE halleyvs::halleyvs Eigen3::Eigen halleyvs_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endfunction()

halleyvs_add_study(bound_study)    # the Cramer-Rao bound at the goal (docs/reach.md)
halleyvs_add_study(reach_study)    # Reach against the paper's laws over seeds and conditions (docs/reach.md)
halleyvs_add_study(reach_noise_study) # Reach deciding from its covariance, per noise level: NEES, efficiency (docs/reach.md)
halleyvs_add_study(waypoint_study) # the predicted tilt error of a waypoint, which chose Reach's (docs/reach.md)
halleyvs_add_study(sstar_study)    # how precisely s* taught from N frames defines the goal (docs/teach-by-showing.md)
halleyvs_add_study(pose_study)     # the pose estimators in closed loop (options in its header)
halleyvs_add_study(image_study)    # the image sensor's centroid noise and perspective bias (docs/image-measurement.md)
halleyvs_add_study(reach_dynamics_study) # Reach on a robot's latency, lag, odometry and calibration (docs/reach.md)
# Reach told a focal length, a principal point, the encoders' timing or the dynamics a little wrong (issue 36).
halleyvs_add_study(calibration_study)
target_link_libraries(calibration_study PRIVATE CLI11::CLI11)
# A user's ReachTask loop as written outside the project, on scenes the tests do not use (docs/reach.md, issue 43);
# halleyvs::core alone. (apps/studies/user_loop.py is its Python twin.)
add_executable(user_loop_study user_loop_study.cpp)
target_link_libraries(user_loop_study PRIVATE halleyvs::core halleyvs_warnings)
# hvs::DotTracker on ViSP's cube sequence, drawn (docs/image-measurement.md); halleyvs::core alone.
add_executable(cube_tracking cube_tracking.cpp)
target_link_libraries(cube_tracking PRIVATE halleyvs::core halleyvs_warnings)
# "Never worse than vpDot2": plain vpDot2 and hvs::DotTracker on ViSP's recorded dot sequences at frame steps 1 to 8,
# the table and the picture of docs/image-measurement.md (tests/sequence_check.h, shared with test_sequence_check);
# halleyvs::core alone.
add_executable(sequence_study sequence_study.cpp)
target_link_libraries(sequence_study PRIVATE halleyvs::core halleyvs_warnings)
target_include_directories(sequence_study PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(sequence_study PRIVATE
                           HVS_SEQUENCE_FIGURE="${CMAKE_CURRENT_SOURCE_DIR}/sequence_figure.py")
# The cost of hvs::DotTracker against plain vpDot2 on mire-2, at 384 x 288 and 640 x 480 (docs/performance.md);
# halleyvs::core alone.
add_executable(tracker_cost_study tracker_cost_study.cpp)
target_link_libraries(tracker_cost_study PRIVATE halleyvs::core halleyvs_warnings)
