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
halleyvs_add_test(test_halley_scalar test_halley_scalar.cpp)
halleyvs_add_test(test_pose_estimator test_pose_estimator.cpp)
halleyvs_add_test(test_laws test_laws.cpp)
halleyvs_add_test(test_scenario test_scenario.cpp)
target_compile_definitions(test_scenario PRIVATE HVS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
halleyvs_add_test(test_simulation test_simulation.cpp)
target_compile_definitions(test_simulation PRIVATE HVS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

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

# The apps: smoke runs (help, short runs, same seed same CSV) and bad input (exit 2, one line, nothing lost).
if(HALLEYVS_BUILD_APPS)
  add_test(NAME apps.smoke
    COMMAND ${CMAKE_COMMAND} -DSERVO=$<TARGET_FILE:hvs-servo> -DFIG2=$<TARGET_FILE:hvs-fig2> -DPLOT=ON
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_smoke.cmake)
  set_tests_properties(apps.smoke PROPERTIES LABELS apps TIMEOUT 300)
  set(hvs_bad_servo
    "lambda|--lambda,-1|^hvs-servo: --lambda: must be a finite number > 0, got -1$"
    "lambda_nan|--lambda,nan|--lambda: must be a finite number > 0, got nan"
    "lambda_text|--lambda,abc|--lambda"
    "threshold|--threshold,1|--threshold: must be a finite number in \\(0, 1\\), got 1"
    "iterations|--iterations,0|--iterations: must be an integer >= 1, got 0"
    "noise|--noise-px,-0.1|--noise-px: must be a finite number >= 0, got -0.1"
    "depth|--depth,guess|--depth: unknown depth mode 'guess'"
    "law|--law,X|--law: unknown law 'X' \\(expected D, C, M, G, N, K, Ks, Ki\\)"
    "unknown_option|--lamda,1|lamda"
    "missing_file|--scenario,@WORK@/none.json|none.json: cannot read the scenario file"
    "bad_json|--scenario,@WORK@/out.csv|out.csv: invalid JSON")
  foreach(case IN LISTS hvs_bad_servo)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 expect)
    set(args_escaped "${args},--output,@OUT@")
    add_test(NAME apps.bad_input.servo.${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-servo> "-DARGS=${args_escaped}" "-DEXPECT=${expect}"
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bad/servo_${name}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_bad_input.cmake)
    set_tests_properties(apps.bad_input.servo.${name} PROPERTIES LABELS apps)
  endforeach()
  # Arguments are separated by commas (the driver splits them).
  # A scenario file with an unknown key and one with a wrong type, through the app.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_unknown_key.json "{\"servo\": {\"lamda\": 0.5}}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_type.json "{\"noise\": {\"sigma_px\": \"0.1\"}}")
  add_test(NAME apps.bad_input.servo.unknown_key
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-servo>
            "-DARGS=--scenario,${CMAKE_CURRENT_BINARY_DIR}/apps_bad_unknown_key.json,--output,@OUT@"
            "-DEXPECT=unknown key 'servo.lamda'" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bad/servo_unknown_key
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_bad_input.cmake)
  add_test(NAME apps.bad_input.servo.wrong_type
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-servo>
            "-DARGS=--scenario,${CMAKE_CURRENT_BINARY_DIR}/apps_bad_type.json,--output,@OUT@"
            "-DEXPECT=noise.sigma_px: expected a number, got \"0.1\"" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bad/servo_type
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_bad_input.cmake)
  add_test(NAME apps.bad_input.fig2.seeds
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-fig2> "-DARGS=--output-dir,@WORK@,--seeds,-1"
            "-DEXPECT=--seeds: must be an integer >= 0, got -1" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bad/fig2_seeds
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_bad_input.cmake)
  add_test(NAME apps.bad_input.fig2.lambda
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-fig2> "-DARGS=--output-dir,@WORK@,--lambda,0"
            "-DEXPECT=--lambda: must be a finite number > 0, got 0" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bad/fig2_lambda
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_bad_input.cmake)
  set_tests_properties(apps.bad_input.servo.unknown_key apps.bad_input.servo.wrong_type apps.bad_input.fig2.seeds
                       apps.bad_input.fig2.lambda PROPERTIES LABELS apps)
endif()
