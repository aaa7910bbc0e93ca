find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest executable per topic; every TEST is its own ctest entry.
function(halleyvs_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE halleyvs::halleyvs Eigen3::Eigen GTest::gtest GTest::gtest_main halleyvs_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

halleyvs_add_test(test_point_features test_point_features.cpp)
halleyvs_add_test(test_hessians test_hessians.cpp)
halleyvs_add_test(test_pose_estimator test_pose_estimator.cpp)
halleyvs_add_test(test_laws test_laws.cpp)
# Closed-loop study of the pose estimators (a program, not a ctest); options in the header of pose_study.cpp.
add_executable(pose_study pose_study.cpp)
target_link_libraries(pose_study PRIVATE halleyvs::halleyvs Eigen3::Eigen halleyvs_warnings)

# A project outside the repository links the installed halleyvs::halleyvs via find_package.
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600)

# The example of a user's own servo loop with hvs::makeLaw("Ki"): a short smoke run.
if(TARGET hvs-servo-loop-example)
  add_test(NAME app.servo-loop-example COMMAND hvs-servo-loop-example --iterations 100)
  set_tests_properties(app.servo-loop-example PROPERTIES LABELS app TIMEOUT 60)
endif()

