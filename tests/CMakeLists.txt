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

# A project outside the repository links the installed halleyvs::halleyvs via find_package.
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600)
