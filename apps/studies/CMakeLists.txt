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
# hvs::DotTracker on ViSP's cube sequence, drawn (docs/image-measurement.md); halleyvs::core alone.
add_executable(cube_tracking cube_tracking.cpp)
target_link_libraries(cube_tracking PRIVATE halleyvs::core halleyvs_warnings)
