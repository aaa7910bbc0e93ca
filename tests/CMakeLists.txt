find_package(GTest REQUIRED)
include(GoogleTest)

# A TIMEOUT here is a guard against a hang, never a timing: each is at least 15 times the test's time on a loaded
# 2-core machine (docs/verification.md, "Tests that wait"); tests without one get tests/run.sh's --timeout.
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
halleyvs_add_test(test_calibration_state test_calibration_state.cpp)
halleyvs_add_test(test_reach_calibration test_reach_calibration.cpp)
halleyvs_add_test(test_laws test_laws.cpp)
halleyvs_add_test(test_damped_laws test_damped_laws.cpp)
halleyvs_add_test(test_numerical_features test_numerical_features.cpp)
halleyvs_add_test(test_ellipse_fit test_ellipse_fit.cpp)
halleyvs_add_test(test_scenario test_scenario.cpp)
target_compile_definitions(test_scenario PRIVATE HVS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
halleyvs_add_test(test_scenario_keys test_scenario_keys.cpp)
target_compile_definitions(test_scenario_keys PRIVATE HVS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
halleyvs_add_test(test_simulation test_simulation.cpp)
target_compile_definitions(test_simulation PRIVATE HVS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
halleyvs_add_test(test_circle test_circle.cpp)
target_compile_definitions(test_circle PRIVATE HVS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
halleyvs_add_test(test_sweep test_sweep.cpp)
halleyvs_add_test(test_campaign test_campaign.cpp)
halleyvs_add_test(test_adversarial test_adversarial.cpp)
halleyvs_add_test(test_pipeline test_pipeline.cpp)
halleyvs_add_test(test_information_bound test_information_bound.cpp)
halleyvs_add_test(test_reach test_reach.cpp)
halleyvs_add_test(test_trajectory_metrics test_trajectory_metrics.cpp)
halleyvs_add_test(test_image_sensor test_image_sensor.cpp)
halleyvs_add_test(test_occlusions test_occlusions.cpp)
halleyvs_add_test(test_servo test_servo.cpp)
halleyvs_add_test(test_teach_by_showing test_teach_by_showing.cpp)
# hvs::ReachTask in a user's loop: linked with halleyvs::core alone, as a robot program is.
foreach(core_test test_reach_task test_goal_prediction test_robot_dynamics test_disc_centroid test_output_file
        test_gray_level_centroid test_reach_partial_frames test_reach_arrived)
  add_executable(${core_test} ${core_test}.cpp)
  target_link_libraries(${core_test} PRIVATE halleyvs::core GTest::gtest GTest::gtest_main halleyvs_warnings)
  gtest_discover_tests(${core_test} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Projects outside the repository link the installed library via find_package: halleyvs::halleyvs (the laws and a
# simulation header), and halleyvs::core alone (a ReachTask loop, as a robot program).
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCONSUMER=consumer
          -DEXE=consumer -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
add_test(NAME install.consumer_core
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DCONSUMER=consumer-core -DEXE=consumer_core -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_core
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
set_tests_properties(install.consumer install.consumer_core PROPERTIES LABELS install TIMEOUT 600)
# The core's headers never include the simulation's nor nlohmann-json (a robot links the core without them).
add_test(NAME layout.core_headers
  COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include/halleyvs -P ${CMAKE_CURRENT_SOURCE_DIR}/core_headers.cmake)
set_tests_properties(layout.core_headers PROPERTIES LABELS unit)

# The manual (tests/docs_check.py): every page of docs/ reachable from docs/README.md, no broken relative link or
# anchor in README.md and docs/, no issue number nor "the bar"; and the check fails on copies broken each way.
add_test(NAME docs.check COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_check.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs.check_can_fail
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_check.py --self-test ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.check docs.check_can_fail PROPERTIES LABELS docs TIMEOUT 120)

# ViSP's tutorial-ibvs-4pts loop with hvs::Servo and setLaw("Ki"): a short smoke run.
if(TARGET hvs-servo-loop-example)
  add_test(NAME app.servo-loop-example COMMAND hvs-servo-loop-example --iterations 100)
  set_tests_properties(app.servo-loop-example PROPERTIES LABELS app TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "^law Ki after 100 iterations: last [|]e[|] = ")
endif()

# The tutorial's loop (apps/tutorials/reach-loop, docs/tutorial-reach-loop.md): it exits 0 only when the task reports
# the paper's goal reached and the true camera is within 1 mm and 0.1 deg of it; the Viper850 arm in real time too
# (label robot, as robot.lab-simulator-viper850).
if(TARGET hvs-tutorial-reach-loop)
  add_test(NAME tutorial.reach-loop COMMAND hvs-tutorial-reach-loop)
  set_tests_properties(tutorial.reach-loop PROPERTIES LABELS app TIMEOUT 300)
  add_test(NAME robot.tutorial-reach-loop-viper850 COMMAND hvs-tutorial-reach-loop --robot viper850)
  set_tests_properties(robot.tutorial-reach-loop-viper850 PROPERTIES LABELS robot TIMEOUT 600)
  # A loop short enough to copy: at most 150 lines, its comments included.
  add_test(NAME tutorial.reach-loop.length
    COMMAND /usr/bin/python3 -c "import sys; n = len(open(sys.argv[1]).read().splitlines()); print(sys.argv[1], n, 'lines (at most 150)'); sys.exit(n > 150)"
            ${PROJECT_SOURCE_DIR}/apps/tutorials/reach-loop/main.cpp)
  set_tests_properties(tutorial.reach-loop.length PROPERTIES LABELS app)
  add_test(NAME tutorial.reach-loop.usage COMMAND hvs-tutorial-reach-loop --robot puma)
  set_tests_properties(tutorial.reach-loop.usage PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "^usage: .* \\[--robot viper850\\]")
endif()

# ReachTask on rendered frames tracked by vpDot2, to the paper's singular goal: vpSimulatorCamera, and the Viper850 arm
# (real-time thread: about a minute; label robot).
if(TARGET hvs-lab-simulator)
  add_test(NAME app.lab-simulator COMMAND hvs-lab-simulator)
  set_tests_properties(app.lab-simulator PROPERTIES LABELS app TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "robot camera \\(odometry measured\\) after [0-9]+ iterations \\(reached\\): .*: converged")
  add_test(NAME robot.lab-simulator-viper850 COMMAND hvs-lab-simulator --robot viper850)
  set_tests_properties(robot.lab-simulator-viper850 PROPERTIES LABELS robot TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "robot viper850 \\(odometry measured\\) after [0-9]+ iterations \\(reached\\): .*: converged")
  # What the tracker sees, saved headless (--save-frames): the frames read back by libpng, their count, and each dot's
  # mark at its centroid in its state's colour; on the uniform plane (the first and every 25th frame: 4 of 61) and on
  # a card 1.5 mm beyond the dots with camera noise, where the guard falls back in some frames (saved too: 41 of 61).
  add_executable(check_saved_frames check_saved_frames.cpp)
  target_link_libraries(check_saved_frames PRIVATE ${VISP_LIBRARIES} halleyvs_warnings)
  target_include_directories(check_saved_frames SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  add_test(NAME app.lab-simulator.save-frames
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-lab-simulator> -DCHECK=$<TARGET_FILE:check_saved_frames>
            -DARGS= -DITERATIONS=60 -DEVERY=25 -DEXPECT_SAVED=4 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/saved_frames_plane
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test_saved_frames.cmake)
  # The first moment (--moment-centroid): the default fitted edge no longer falls back on this card (issue 44), the
  # first moment's guard does, which exercises the saving of the frames with a fallback.
  add_test(NAME app.lab-simulator.save-frames-card
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-lab-simulator> -DCHECK=$<TARGET_FILE:check_saved_frames>
            "-DARGS=--card-margin,1.5,--noise,3,--moment-centroid" -DITERATIONS=60 -DEVERY=25 -DMIN_FALLBACKS=1
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/saved_frames_card -P ${CMAKE_CURRENT_SOURCE_DIR}/test_saved_frames.cmake)
  set_tests_properties(app.lab-simulator.save-frames app.lab-simulator.save-frames-card PROPERTIES
                       LABELS app TIMEOUT 600)
  # The calibration errors (issue 36): bad values refused naming them, and a short run of each option whose log says it
  # took effect (tests/test_example_calibration.cmake).
  add_test(NAME app.lab-simulator.calibration-errors
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-lab-simulator>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_calibration -P ${CMAKE_CURRENT_SOURCE_DIR}/test_example_calibration.cmake)
  set_tests_properties(app.lab-simulator.calibration-errors PROPERTIES LABELS app TIMEOUT 600)
  # --display without an X display: one line naming it (exit 1), never a crash.
  add_test(NAME app.lab-simulator.display-without-x
    COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY $<TARGET_FILE:hvs-lab-simulator> --display --iterations 2)
  set_tests_properties(app.lab-simulator.display-without-x PROPERTIES LABELS app
                       PASS_REGULAR_EXPRESSION "^hvs-lab-simulator: --display: no X display \\(DISPLAY is not set\\)")
endif()

# The apps: smoke runs (help, short runs, same seed same CSV) and bad input (exit 2, one line, nothing lost).
if(HALLEYVS_BUILD_APPS)
  add_test(NAME apps.smoke
    COMMAND ${CMAKE_COMMAND} -DSERVO=$<TARGET_FILE:hvs-servo> -DFIG2=$<TARGET_FILE:hvs-fig2> -DPLOT=ON
            -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_smoke.cmake)
  set_tests_properties(apps.smoke PROPERTIES LABELS apps TIMEOUT 900)
  # The calibration errors in hvs-servo (issue 36): the run's log says its conditions (their effect on the loop:
  # test_pipeline's Pipeline.TheLoopGivesEachFrameLateWithThePoseReadThen and RobotEncodersReadLate...).
  add_test(NAME apps.servo-calibration-errors
    COMMAND hvs-servo --law Reach --odometry measured --encoder-delay 1.5 --focal-error -1 --lag-model per_frame
            --time-constant 0.1 --iterations 40 --output ${CMAKE_CURRENT_BINARY_DIR}/servo-calibration.csv)
  set_tests_properties(apps.servo-calibration-errors PROPERTIES LABELS apps TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "calibration: the task told px 792 py 792 u0 320 v0 240 \\(focal error -1 %, the camera's px 800 u0 320 v0 240\\); encoders read 1.5 frames after each exposure \\(told 0\\); the robot's lag applied once per frame\nstatus max-iterations after 40 iterations")
  # Reach under the image chain on the card scene (data/card-scene.json: a card 1.5 mm beyond the dots in a bright
  # room, noise 10 gray levels, the gray-level centroid): converged (measured: 10 of 10 seeds 9001-9010).
  add_test(NAME apps.servo-reach-card
    COMMAND hvs-servo --scenario ${PROJECT_SOURCE_DIR}/data/card-scene.json --law Reach --seed 9001
            --output ${CMAKE_CURRENT_BINARY_DIR}/servo-reach-card.csv)
  set_tests_properties(apps.servo-reach-card PROPERTIES LABELS apps TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "on a card 0.0015 m beyond the dots in a room of gray 200.*status converged")
  # Occlusions (issue 37): Reach with dot 2 hidden 15 frames and every dot 8 frames, the point sensor and the image
  # chain; the CSV's visibility columns exactly the option's frames, reached within 1 mm / 0.1 deg, the scenario key
  # the same CSV byte for byte, the rows before the first occlusion those of the run without (servo_occlusions_check.py).
  add_test(NAME apps.servo-occlusions
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/servo_occlusions_check.py $<TARGET_FILE:hvs-servo>
            ${CMAKE_CURRENT_BINARY_DIR}/servo_occlusions)
  add_test(NAME apps.servo-occlusions-image
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/servo_occlusions_check.py $<TARGET_FILE:hvs-servo>
            ${CMAKE_CURRENT_BINARY_DIR}/servo_occlusions_image --measurement image)
  set_tests_properties(apps.servo-occlusions apps.servo-occlusions-image PROPERTIES LABELS apps TIMEOUT 300)
  # hvs_bad_input(<name> <app target> <stderr regex> <comma-separated args> [-DSTATUS=1 ...]): one case of
  # test_apps_bad_input.cmake; hvs-fig2 also gets --output-dir @WORK@ when its args give none, hvs-servo and
  # hvs-sweep --output @OUT@ (the file that must stay untouched).
  function(hvs_bad_input name app expect args)
    if(app STREQUAL "hvs-fig2" AND NOT args MATCHES "--output-dir")
      set(args "${args},--output-dir,@WORK@")
    elseif(NOT app STREQUAL "hvs-fig2" AND NOT args MATCHES "--output")
      set(args "${args},--output,@OUT@")
    endif()
    add_test(NAME apps.bad_input.${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${app}> "-DARGS=${args}" "-DEXPECT=${expect}"
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_bad/${name} ${ARGN}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_bad_input.cmake)
    set_tests_properties(apps.bad_input.${name} PROPERTIES LABELS apps)
  endfunction()
  # hvs_bad_option_cases(<prefix> <app target> <case>...): each case "<name>|<comma-separated args>|<stderr regex>"
  # is hvs_bad_input(<prefix>.<name> ...).
  function(hvs_bad_option_cases prefix app)
    foreach(case IN LISTS ARGN)
      string(REPLACE "|" ";" parts "${case}")
      list(GET parts 0 name)
      list(GET parts 1 args)
      list(GET parts 2 expect)
      hvs_bad_input(${prefix}.${name} ${app} "${expect}" "${args}")
    endforeach()
  endfunction()
  set(hvs_bad_servo
    "lambda|--lambda,-1|^hvs-servo: --lambda: must be a finite number > 0, got -1$"
    "lambda_nan|--lambda,nan|--lambda: must be a finite number > 0, got nan"
    "lambda_text|--lambda,abc|Could not convert: --lambda = abc"
    "lambda_inf|--lambda,inf|--lambda: must be a finite number > 0, got inf"
    "lambda_zero|--lambda,0|--lambda: must be a finite number > 0, got 0"
    "lambda_missing_value|--lambda|--lambda"
    "lambda1|--lambda1,0|--lambda1: must be a finite number > 0, got 0"
    "lambda1_inf|--lambda1,-inf|--lambda1: must be a finite number > 0, got -inf"
    "lambda1_text|--lambda1,x1|Could not convert: --lambda1 = x1"
    "threshold_zero|--threshold,0|--threshold: must be a finite number in \\(0, 1\\), got 0"
    "threshold_nan|--threshold,nan|--threshold: must be a finite number in \\(0, 1\\), got nan"
    "threshold_text|--threshold,1e-4x|Could not convert: --threshold = 1e-4x"
    "card_margin_mm|--card-margin,1.5|^hvs-servo: --card-margin: must be a finite number in \\[0, 0.1\\] \\(m\\), got 1.5$"
    "iterations_negative|--iterations,-5|--iterations: must be an integer >= 1, got -5"
    "iterations_fraction|--iterations,1.5|--iterations: must be an integer >= 1, got 1.5"
    "iterations_text|--iterations,ten|--iterations: must be an integer >= 1, got ten"
    "iterations_huge|--iterations,4294967296|--iterations: must be at most 10000000 .the work of one run., got 4294967296"
    "noise_inf|--noise-px,inf|--noise-px: must be a finite number >= 0, got inf"
    "noise_nan|--noise-px,nan|--noise-px: must be a finite number >= 0, got nan"
    "noise_text|--noise-px,0.1px|Could not convert: --noise-px = 0.1px"
    "seed_negative|--seed,-1|--seed: must be an integer in .0, 2\\^64\\), got -1"
    "seed_text|--seed,0x10|--seed: must be an integer in .0, 2\\^64\\), got 0x10"
    "scenario_folder|--scenario,@WORK@|: cannot read the scenario file \\(it is a folder\\)"
    "scenario_empty|--scenario,/dev/null|/dev/null: invalid JSON"
    "threshold|--threshold,1|--threshold: must be a finite number in \\(0, 1\\), got 1"
    "iterations|--iterations,0|--iterations: must be an integer >= 1, got 0"
    "noise|--noise-px,-0.1|--noise-px: must be a finite number >= 0, got -0.1"
    "depth|--depth,guess|--depth: unknown depth mode 'guess'"
    "measurement|--measurement,video|--measurement: unknown measurement 'video' \\(expected gaussian or image\\)"
    "law|--law,X|^hvs-servo: --law: unknown law 'X' \\(expected D, C, M, G, N, K, Ks, Ki"
    "unknown_option|--lamda,1|lamda"
    "missing_file|--scenario,@WORK@/none.json|none.json: cannot read the scenario file"
    "bad_json|--scenario,@WORK@/out.csv|out.csv: invalid JSON")
  hvs_bad_option_cases(servo hvs-servo ${hvs_bad_servo})
  # --hide (scenario key occlusions, issue 37): the form, each field's range, and the laws that need every point.
  set(hvs_bad_hide
    "form|--law,Reach,--hide,2:60|^hvs-servo: --hide: expected DOT:FROM:FRAMES, three integers .DOT 1-based, 0: every dot. FROM the first iteration hidden, >= 1. FRAMES >= 1., got '2:60'$"
    "form_text|--law,Reach,--hide,2:sixty:15|^hvs-servo: --hide: expected DOT:FROM:FRAMES, .*, got '2:sixty:15'$"
    "form_four|--law,Reach,--hide,2:60:15:1|^hvs-servo: --hide: expected DOT:FROM:FRAMES, .*, got '2:60:15:1'$"
    "dot|--law,Reach,--hide,4:60:15|^hvs-servo: --hide 4:60:15: the dot must be an integer in .0, 3. .1-based. 0: every dot. the target has 3 points., got 4$"
    "from|--law,Reach,--hide,2:0:15|^hvs-servo: --hide 2:0:15: from must be an integer in .1, 10000000. .iteration 0 sees every dot: the tracker and the filters start there., got 0$"
    "frames|--law,Reach,--hide,2:60:-3|^hvs-servo: --hide 2:60:-3: frames must be an integer in .1, 10000000., got -3$"
    "second|--law,Reach,--hide,2:60:15,--hide,1:10:0|^hvs-servo: --hide 1:10:0: frames must be an integer in .1, 10000000., got 0$"
    "law|--law,C,--hide,2:60:15|^hvs-servo: occlusions: law C needs every point in every frame. only Reach and PBVS take partial frames .ReachTask::computeControlLaw.points, visible..: remove the occlusions or run Reach, got ..2,60,15..$"
    "circle|--scenario,${PROJECT_SOURCE_DIR}/data/centered-circle.json,--hide,1:60:15|^hvs-servo: --hide: needs a point target .a hidden dot is one of target.points.. this scenario's target is a circle$")
  hvs_bad_option_cases(servo.hide hvs-servo ${hvs_bad_hide})
  hvs_bad_input(fig2.hide_law hvs-fig2
                "^hvs-fig2: --laws: law 'C': occlusions: law C needs every point in every frame. only Reach and PBVS"
                "--laws,C,Reach,--hide,2:60:15")
  # --odometry-error (robot.odometry.scale_error) in every app that reads a scenario.
  hvs_bad_input(servo.odometry hvs-servo "^hvs-servo: --odometry-error: must be a finite number >= 0, got -0.01$"
                "--odometry-error,-0.01")
  hvs_bad_input(servo.odometry_nan hvs-servo "--odometry-error: must be a finite number >= 0, got nan$"
                "--odometry-error,nan")
  hvs_bad_input(fig2.odometry hvs-fig2 "^hvs-fig2: --odometry-error: must be a finite number >= 0, got -1$"
                "--odometry-error,-1")
  # The fuzzer's finding (tests/fuzz/corpus/fig2_options/finding-odometry_error_huge): Reach's planner, at construction,
  # inverted a matrix whose condition exceeded double precision, and ViSP's LU aborted.
  hvs_bad_input(fig2.odometry_huge hvs-fig2
                "^hvs-fig2: --odometry-error: must be at most 0.5 .a relative error of 50 %., got 29100$"
                "--odometry-error,29100")
  hvs_bad_input(servo.goal hvs-servo "^hvs-servo: --goal: expected model, image or taught, got 'cad'$" "--goal,cad")
  hvs_bad_input(servo.goal_circle hvs-servo
                "^hvs-servo: --goal: 'image' needs a point target .Reach learns a goal from points.; this scenario's target is a circle: use model$"
                "--scenario,${PROJECT_SOURCE_DIR}/data/centered-circle.json,--goal,image")
  hvs_bad_input(servo.rest_frames hvs-servo "^hvs-servo: --rest-frames: must be an integer in .1, 100000., got 0$"
                "--rest-frames,0")
  hvs_bad_input(servo.rest_frames_text hvs-servo "--rest-frames: must be an integer in .1, 100000., got 2.5$"
                "--rest-frames,2.5")
  # The robot's dynamics and Reach's odometry (issue 28), in every app that reads a scenario.
  hvs_bad_input(servo.latency hvs-servo "^hvs-servo: --latency-frames: must be an integer in .0, 1000., got 1001$"
                "--latency-frames,1001")
  hvs_bad_input(servo.latency_text hvs-servo "^hvs-servo: --latency-frames: must be an integer in .0, 1000., got 2.5$"
                "--latency-frames,2.5")
  hvs_bad_input(servo.time_constant hvs-servo
                "^hvs-servo: --time-constant: must be a finite number in .0, 10. .s., got -0.1$" "--time-constant,-0.1")
  hvs_bad_input(servo.odometry_source hvs-servo
                "^hvs-servo: --odometry: expected commanded, declared or measured, got 'wheels'$" "--odometry,wheels")
  hvs_bad_input(fig2.latency hvs-fig2 "^hvs-fig2: --latency-frames: must be an integer in .0, 1000., got -1$"
                "--latency-frames,-1")
  hvs_bad_input(fig2.kinematic hvs-fig2 "^hvs-fig2: --kinematic-error: must be a finite number in .0, 0.5., got 1$"
                "--kinematic-error,1")
  # The calibration errors (issue 36): the encoders' delay, the lag model and the focal error the task is told.
  hvs_bad_input(servo.encoder_delay hvs-servo
                "^hvs-servo: --encoder-delay: must be a finite number in .-25, 25. .frames., got -25.5$" "--encoder-delay,-25.5")
  hvs_bad_input(servo.encoder_delay_taught hvs-servo
                "^hvs-servo: robot.odometry.delay_frames: a goal taught .reach.goal taught. reads the encoders at each exposure; late encoders need reach.goal model or image, got 1$"
                "--encoder-delay,1,--goal,taught")
  hvs_bad_input(servo.lag_model hvs-servo
                "^hvs-servo: --lag-model: expected continuous or per_frame, got 'smooth'$" "--lag-model,smooth")
  hvs_bad_input(servo.focal_error hvs-servo
                "^hvs-servo: --focal-error: must be a finite number in .-50, 50. .%., got 50$" "--focal-error,50")
  hvs_bad_input(fig2.focal_error hvs-fig2
                "^hvs-fig2: --focal-error: must be a finite number in .-50, 50. .%., got nan$" "--focal-error,nan")
  hvs_bad_input(fig2.encoder_delay hvs-fig2
                "^hvs-fig2: --encoder-delay: must be a finite number in .-25, 25. .frames., got 26$" "--encoder-delay,26")
  if(TARGET hvs-sweep)
    hvs_bad_input(sweep.odometry hvs-sweep "^hvs-sweep: --odometry-error: must be a finite number >= 0, got inf$"
                  "--odometry-error,inf")
    hvs_bad_input(sweep.time_constant hvs-sweep "^hvs-sweep: --time-constant: must be a finite number in .0, 10. .s., got nan$"
                  "--time-constant,nan")
    hvs_bad_input(sweep.hide_law hvs-sweep
                  "^hvs-sweep: --laws: law 'C': occlusions: law C needs every point in every frame. only Reach and PBVS"
                  "--laws,C,--hide,2:60:15")
    hvs_bad_input(sweep.hide_form hvs-sweep "^hvs-sweep: --hide: expected DOT:FROM:FRAMES, .*, got .0:60:x.$"
                  "--laws,Reach,--hide,0:60:x")
  endif()
  # A scenario file with an unknown key and one with a wrong type, through the app.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_unknown_key.json "{\"servo\": {\"lamda\": 0.5}}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_type.json "{\"noise\": {\"sigma_px\": \"0.1\"}}")
  hvs_bad_input(servo.unknown_key hvs-servo "unknown key 'servo.lamda'"
                "--scenario,${CMAKE_CURRENT_BINARY_DIR}/apps_bad_unknown_key.json")
  hvs_bad_input(servo.wrong_type hvs-servo "noise.sigma_px: expected a number, got \"0.1\""
                "--scenario,${CMAKE_CURRENT_BINARY_DIR}/apps_bad_type.json")
  hvs_bad_input(fig2.seeds hvs-fig2 "--seeds: must be an integer in .0, 1000000., got -1" "--output-dir,@WORK@,--seeds,-1")
  hvs_bad_input(fig2.lambda hvs-fig2 "--lambda: must be a finite number > 0, got 0" "--output-dir,@WORK@,--lambda,0")

  # Scenario files, each given to both apps: <name>|<JSON>|<stderr regex>.
  set(hvs_bad_json_dir ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_json)
  set(hvs_bad_scenarios
    "two_points|{\"target\": {\"points\": [[0, 0, 0], [0.06, 0, 0]]}}|target.points: needs at least 3 points, got 2"
    "collinear|{\"target\": {\"points\": [[0, 0, 0], [0.06, 0, 0], [0.1, 0, 0]]}}|target.points: the points are"
    "behind_initial|{\"initial_pose\": {\"t\": [0, 0, -0.5]}}|target.points\\[0\\]: behind the camera at initial_pose"
    "behind_desired|{\"desired_pose\": {\"t\": [0, 0, -0.5]}}|target.points\\[0\\]: behind the camera at desired_pose"
    "iterations_type|{\"servo\": {\"iterations\": \"1500\"}}|servo.iterations: expected an integer, got \"1500\""
    "points_type|{\"target\": {\"points\": {\"a\": 1}}}|target.points: expected an array of \\[X, Y, Z\\]"
    "object_type|{\"servo\": 3}|servo: expected an object, got 3"
    "overflow|{\"servo\": {\"lambda\": 1e999}}|invalid JSON: .*number overflow parsing '1e999'"
    "lambda_negative|{\"servo\": {\"lambda\": -1}}|servo.lambda: must be a finite number > 0, got -1"
    "threshold_one|{\"servo\": {\"svd_threshold\": 1}}|servo.svd_threshold: must be a finite number in \\(0, 1\\)"
    "iterations_zero|{\"servo\": {\"iterations\": 0}}|servo.iterations: must be an integer >= 1, got 0"
    "noise_negative|{\"noise\": {\"sigma_px\": -1}}|noise.sigma_px: must be a finite number >= 0, got -1"
    "seed_negative|{\"noise\": {\"seed\": -1}}|noise.seed: must be an integer >= 0, got -1"
    "depth_unknown|{\"depth\": \"guess\"}|depth: unknown depth mode 'guess'"
    "depth_type|{\"depth\": 1}|depth: expected a string"
    "not_object|[1, 2]|expected a JSON object at the top, got \\[1,2\\]"
    "truncated|{\"servo\": {|invalid JSON"
    "damping_negative|{\"servo\": {\"damping\": -1}}|servo.damping: must be a finite number >= 0, got -1"
    "circle_radius|{\"target\": {\"circle\": {\"radius\": -0.05}}}|target.circle.radius: must be a finite number > 0, got -0.05"
    "circle_pose|{\"target\": {\"circle\": {}}, \"depth\": \"pose\"}|depth: 'pose' needs a point target"
    "circle_and_points|{\"target\": {\"circle\": {}, \"points\": []}}|target: give either points or circle, not both"
    "image_radius|{\"measurement\": \"image\", \"image\": {\"dot_radius\": 0}}|image.dot_radius: must be a finite number > 0, got 0"
    "image_overlap|{\"measurement\": \"image\", \"image\": {\"dot_radius\": 0.03}}|image.dot_radius: the dots of points 1 and 2 overlap in the desired frame .*got 0.03"
    "image_noise|{\"image\": {\"intensity_sigma\": -1}}|image.intensity_sigma: must be a finite number >= 0, got -1"
    "goal_unknown|{\"reach\": {\"goal\": \"cad\"}}|reach.goal: expected model, image or taught, got 'cad'"
    "goal_type|{\"reach\": {\"goal\": 1}}|reach.goal: expected a string \\(model, image or taught\\), got 1"
    "goal_circle|{\"target\": {\"circle\": {}}, \"depth\": \"true\", \"reach\": {\"goal\": \"taught\"}}|reach.goal: 'taught' needs a point target"
    "teach_frames_zero|{\"reach\": {\"teach_frames\": 0}}|reach.teach_frames: must be an integer >= 1, got 0"
    "odometry_scale|{\"robot\": {\"odometry\": {\"scale_error\": -0.5}}}|robot.odometry.scale_error: must be a finite number >= 0, got -0.5"
    "odometry_hand_eye|{\"robot\": {\"odometry\": {\"hand_eye_deg\": -1}}}|robot.odometry.hand_eye_deg: must be a finite number in \\[0, 180\\] \\(deg\\), got -1"
    "measurement_unknown|{\"measurement\": \"camera\"}|measurement: unknown measurement 'camera' \\(expected gaussian or image\\)"
    "image_circle|{\"target\": {\"circle\": {}}, \"depth\": \"true\", \"measurement\": \"image\"}|measurement: 'image' needs a point target"
    "outside_initial|{\"initial_pose\": {\"t\": [0.5, 0, 0.5]}}|target.points\\[0\\]: outside the image at initial_pose \\(u = 1120, v = 240 px. the image is 640 x 480\\), got \\[0, 0, 0\\]$"
    "outside_desired|{\"desired_pose\": {\"t\": [0, 0.3, 0.5]}}|target.points\\[0\\]: outside the image at desired_pose \\(u = 320, v = 720 px"
    "circle_outside|{\"target\": {\"circle\": {}}, \"depth\": \"true\", \"initial_pose\": {\"t\": [0.15, 0, 0.5]}}|target.circle \\(contour point [0-9]+\\): outside the image at initial_pose \\(u = 640.2")
  foreach(case IN LISTS hvs_bad_scenarios)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 json)
    list(GET parts 2 expect)
    file(WRITE ${hvs_bad_json_dir}/${name}.json "${json}")
    hvs_bad_input(servo.scenario.${name} hvs-servo "^hvs-servo: .*${name}.json: ${expect}"
                  "--scenario,${hvs_bad_json_dir}/${name}.json")
    hvs_bad_input(fig2.scenario.${name} hvs-fig2 "^hvs-fig2: .*${name}.json: ${expect}"
                  "--scenario,${hvs_bad_json_dir}/${name}.json")
  endforeach()
  # Hostile files (issue 24), given to the three apps: 100000 nested '[' (exit 139 before), a key given twice, a
  # 1-MB value, a key whose work is unbounded. Each: exit 2, one line of at most 400 characters (MAX_LENGTH).
  string(REPEAT "[" 100000 hvs_deep)
  string(REPEAT "x" 1048576 hvs_mb)
  file(WRITE ${hvs_bad_json_dir}/deep.json "${hvs_deep}")
  file(WRITE ${hvs_bad_json_dir}/deep5000.json "{\"target\": ")
  string(REPEAT "[" 5000 hvs_deep)
  file(APPEND ${hvs_bad_json_dir}/deep5000.json "${hvs_deep}")
  string(REPEAT "]" 5000 hvs_deep)
  file(APPEND ${hvs_bad_json_dir}/deep5000.json "${hvs_deep}}")
  file(WRITE ${hvs_bad_json_dir}/twice.json "{\"depth\": \"true\", \"noise\": {\"sigma_px\": 0.1}, \"depth\": \"pose\"}")
  file(WRITE ${hvs_bad_json_dir}/twice_nested.json "{\"servo\": {\"lambda\": 0.5, \"iterations\": 9, \"lambda\": 1}}")
  file(WRITE ${hvs_bad_json_dir}/mb_value.json "{\"depth\": \"${hvs_mb}\"}")
  file(WRITE ${hvs_bad_json_dir}/mb_key.json "{\"${hvs_mb}\": 1}")
  file(WRITE ${hvs_bad_json_dir}/mb_string.json "{\"description\": \"${hvs_mb}")
  file(WRITE ${hvs_bad_json_dir}/blur.json "{\"measurement\": \"image\", \"image\": {\"blur_sigma_px\": 1e6}}")
  file(WRITE ${hvs_bad_json_dir}/iterations.json "{\"servo\": {\"iterations\": 4294967295}}")
  set(hvs_hostile
    "deep|the JSON nests arrays and objects deeper than 32 levels \\(at '\\[0\\]\\[0\\].*[.][.][.]'\\)$"
    "deep5000|the JSON nests arrays and objects deeper than 32 levels \\(at 'target\\[0\\]\\[0\\].*[.][.][.]'\\)$"
    "twice|key 'depth' given twice \\(each key once per object\\)$"
    "twice_nested|key 'servo.lambda' given twice \\(each key once per object\\)$"
    "mb_value|depth: unknown depth mode 'x+[.][.][.]' \\(expected true, desired or pose\\)$"
    "mb_key|unknown key 'x+[.][.][.]' \\(known keys: "
    "mb_string|invalid JSON: .*missing closing quote. last read: '.x+[.][.][.]'$"
    "blur|image.blur_sigma_px: must be a finite number in \\[0, 20\\] \\(px. the work of one frame\\), got 1e.06$"
    "iterations|servo.iterations: must be at most 10000000 \\(the work of one run\\), got 4294967295$")
  foreach(case IN LISTS hvs_hostile)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 expect)
    foreach(app hvs-servo hvs-fig2 hvs-sweep)
      if(TARGET ${app})
        string(REPLACE "hvs-" "" short ${app})
        hvs_bad_input(${short}.hostile.${name} ${app} "^${app}: .*${name}.json: ${expect}"
                      "--scenario,${hvs_bad_json_dir}/${name}.json" -DMAX_LENGTH=400)
      endif()
    endforeach()
  endforeach()
  # Arguments of 100000 characters (Linux takes at most 128 KB in one): the message quotes 60 of them.
  string(REPEAT "x" 100000 hvs_long)
  hvs_bad_input(servo.long_depth hvs-servo "^hvs-servo: --depth: unknown depth mode 'x+[.][.][.]' \\(expected"
                "--depth,${hvs_long}" -DMAX_LENGTH=400)
  hvs_bad_input(servo.long_lambda hvs-servo "^hvs-servo: .*--lambda.*x+[.][.][.]" "--lambda,1${hvs_long}"
                -DMAX_LENGTH=400)
  hvs_bad_input(servo.long_option hvs-servo "^hvs-servo: .*--x+[.][.][.]" "--${hvs_long}" -DMAX_LENGTH=400)
  hvs_bad_input(servo.long_law hvs-servo "^hvs-servo: --law: unknown law 'x+[.][.][.]' \\(expected"
                "--law,${hvs_long}" -DMAX_LENGTH=400)
  hvs_bad_input(fig2.long_seeds hvs-fig2 "^hvs-fig2: --seeds: must be an integer in .0, 1000000., got 1x+[.][.][.]$"
                "--seeds,1${hvs_long}" -DMAX_LENGTH=400)
  if(TARGET hvs-sweep)
    hvs_bad_input(sweep.long_shard hvs-sweep "^hvs-sweep: --shard: expected i/n with 1 <= i <= n, got '1/x+[.][.][.]'$"
                  "--shard,1/${hvs_long}" -DMAX_LENGTH=400)
    hvs_bad_input(sweep.long_laws hvs-sweep "^hvs-sweep: --laws: unknown law 'x+[.][.][.]' \\(expected"
                  "--laws,${hvs_long}" -DMAX_LENGTH=400)
    hvs_bad_input(sweep.max_iterations_bound hvs-sweep
                  "^hvs-sweep: --max-iterations: must be at most 10000000 \\(the work of one run\\), got 10000001$"
                  "--max-iterations,10000001")
  endif()
  hvs_bad_input(servo.scenario_unreadable hvs-servo "locked.json: cannot read the scenario file$"
                "--scenario,@WORK@/locked.json" -DUNREADABLE=@WORK@/locked.json)
  set_tests_properties(apps.bad_input.servo.scenario_unreadable PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  hvs_bad_input(fig2.threads hvs-fig2 "--threads: must be an integer in .1, 1024., got 0$" "--threads,0")
  hvs_bad_input(fig2.threads_hex hvs-fig2 "--threads: must be an integer in .1, 1024., got 0x2$" "--threads,0x2")
  hvs_bad_input(fig2.seeds_hex hvs-fig2 "--seeds: must be an integer in .0, 1000000., got 0x10$" "--seeds,0x10")
  hvs_bad_input(fig2.damping hvs-fig2 "--damping: must be a finite number >= 0, got -0.01$" "--damping,-0.01")
  hvs_bad_input(servo.damping hvs-servo "--damping: must be a finite number >= 0, got -0.01$" "--damping,-0.01")
  hvs_bad_input(servo.circle_depth_pose hvs-servo "--depth: 'pose' needs a point target .* got pose$"
                "--scenario,${PROJECT_SOURCE_DIR}/data/centered-circle.json,--depth,pose")
  hvs_bad_input(fig2.circle_depth_pose hvs-fig2 "--depth: 'pose' needs a point target .* got pose$"
                "--scenario,${PROJECT_SOURCE_DIR}/data/centered-circle.json,--depth,pose")
  hvs_bad_input(fig2.python hvs-fig2 "--python: not an executable file, got /nonexistent/python3$"
                "--python,/nonexistent/python3")
  hvs_bad_input(fig2.seeds_text hvs-fig2 "--seeds: must be an integer in .0, 1000000., got abc$" "--seeds,abc")
  hvs_bad_input(fig2.iterations_text hvs-fig2 "--iterations: must be an integer >= 1, got 1e3$" "--iterations,1e3")
  hvs_bad_input(fig2.depth hvs-fig2 "--depth: unknown depth mode 'Pose'" "--depth,Pose")
  # --laws (any of hvs::controllerNames(), each once; Reach and PBVS need a point target).
  hvs_bad_input(fig2.laws hvs-fig2 "^hvs-fig2: --laws: unknown law 'Rech' \\(expected D, C, M, .*, Reach, PBVS\\)$"
                "--laws,C,--laws,Rech")
  hvs_bad_input(fig2.laws_twice hvs-fig2 "^hvs-fig2: --laws: law 'Reach' given twice$"
                "--laws,Reach,--laws,C,--laws,Reach")
  hvs_bad_input(fig2.laws_circle hvs-fig2 "^hvs-fig2: --laws: law 'PBVS': .*needs a point target, got circle$"
                "--scenario,${PROJECT_SOURCE_DIR}/data/centered-circle.json,--laws,PBVS")
  # An output folder that cannot be created or written: exit 1, one line, nothing else touched.
  hvs_bad_input(servo.output_under_a_file hvs-servo
                "^hvs-servo: .*/out.csv/run.csv: cannot create a temporary file in its folder \\(Not a directory"
                "--output,@WORK@/out.csv/run.csv" -DSTATUS=1)
  hvs_bad_input(servo.output_folder_missing hvs-servo
                "/missing/run.csv: cannot create a temporary file in its folder \\(No such file or directory"
                "--output,@WORK@/missing/run.csv" -DSTATUS=1)
  hvs_bad_input(servo.output_is_a_folder hvs-servo "^hvs-servo: .*/servo.output_is_a_folder: is a folder, not a file$"
                "--output,@WORK@" -DSTATUS=1)
  hvs_bad_input(fig2.output_dir_under_a_file hvs-fig2
                "^hvs-fig2: .*/out.csv/fig: cannot create the output folder \\(Not a directory\\)$"
                "--output-dir,@WORK@/out.csv/fig" -DSTATUS=1)
  hvs_bad_input(fig2.output_dir_is_a_file hvs-fig2 "^hvs-fig2: .*/out.csv: not a folder$"
                "--output-dir,@WORK@/out.csv" -DSTATUS=1)

  # The scenario format's JSON Schema and reference page are the table of keys' (scenario_keys.h), and the schema
  # agrees with the reader on every shipped scenario, the fuzz corpus and the suite's good and bad scenarios.
  foreach(kind_file IN ITEMS "schema|data/scenario.schema.json|schema_generated" "page|docs/scenario.md|reference_page")
    string(REPLACE "|" ";" parts "${kind_file}")
    list(GET parts 0 kind)
    list(GET parts 1 file)
    list(GET parts 2 name)
    add_test(NAME scenario.${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-scenario-reference> -DKIND=${kind}
              -DFILE=${PROJECT_SOURCE_DIR}/${file} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/scenario_${name}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_generated.cmake)
    set_tests_properties(scenario.${name} PROPERTIES LABELS apps)
  endforeach()
  add_test(NAME scenario.schema_validates
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenario_schema_check.py
            ${PROJECT_SOURCE_DIR}/data/scenario.schema.json $<TARGET_FILE:hvs-scenario-reference>
            ${PROJECT_SOURCE_DIR}/data/paper-fig2.json ${PROJECT_SOURCE_DIR}/data/centered-circle.json
            ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/scenario ${hvs_bad_json_dir}
            ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_unknown_key.json ${CMAKE_CURRENT_BINARY_DIR}/apps_bad_type.json
            ${CMAKE_CURRENT_SOURCE_DIR}/test_scenario.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_adversarial.cpp)
  set_tests_properties(scenario.schema_validates PROPERTIES LABELS apps)

  # Ctrl-C: SIGINT / SIGTERM in the middle of long runs keep the earlier files and leave no temporary file.
  add_test(NAME apps.interrupt
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_interrupt.sh $<TARGET_FILE:hvs-servo>
            $<TARGET_FILE:hvs-fig2> ${CMAKE_CURRENT_BINARY_DIR}/apps_interrupt $<$<TARGET_EXISTS:hvs-sweep>:$<TARGET_FILE:hvs-sweep>>)
  set_tests_properties(apps.interrupt PROPERTIES LABELS apps TIMEOUT 600)
  # Outputs that are not plain files (issue 30): links, FIFOs, /dev/stdout, device nodes, /dev/full.
  add_test(NAME apps.outputs
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_outputs.sh $<TARGET_FILE:hvs-servo> $<TARGET_FILE:hvs-fig2>
            ${CMAKE_CURRENT_BINARY_DIR}/apps_outputs $<$<TARGET_EXISTS:hvs-sweep>:$<TARGET_FILE:hvs-sweep>>)
  set_tests_properties(apps.outputs PROPERTIES LABELS apps TIMEOUT 600)
  # Endless inputs (issue 30): /dev/zero and /dev/urandom as a scenario or a sweep part fail at their first NUL byte;
  # an endless text (a FIFO of spaces) at its bound. Exit 2, one line naming the file and the bound.
  set(hvs_nul "the scenario file is not text: a NUL byte at byte [0-9]+ \\(at most 4194304 bytes of text are read\\)$")
  hvs_bad_input(servo.scenario_zero hvs-servo "^hvs-servo: /dev/zero: ${hvs_nul}" "--scenario,/dev/zero")
  hvs_bad_input(servo.scenario_urandom hvs-servo "^hvs-servo: /dev/urandom: ${hvs_nul}" "--scenario,/dev/urandom")
  hvs_bad_input(fig2.scenario_zero hvs-fig2 "^hvs-fig2: /dev/zero: ${hvs_nul}" "--scenario,/dev/zero")
  hvs_bad_input(servo.scenario_endless_text hvs-servo
                "^hvs-servo: .*/endless.fifo: the scenario file is longer than its bound, 4194304 bytes$"
                "--scenario,@WORK@/endless.fifo" -DENDLESS_FIFO=@WORK@/endless.fifo)
  if(TARGET hvs-sweep)
    hvs_bad_input(sweep.scenario_urandom hvs-sweep "^hvs-sweep: /dev/urandom: ${hvs_nul}" "--scenario,/dev/urandom")
    hvs_bad_input(sweep.merge_zero hvs-sweep
                  "^hvs-sweep: merge: /dev/zero: the file is not text: a NUL byte at byte 1 \\(at most 536870912 bytes"
                  "merge,/dev/zero,--output,@OUT@")
  endif()
  # A run made to diverge: status and reason on stdout, no NaN or inf in the CSV.
  add_test(NAME apps.diverge
    COMMAND ${CMAKE_COMMAND} -DSERVO=$<TARGET_FILE:hvs-servo> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_diverge
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test_apps_diverge.cmake)
  set_tests_properties(apps.diverge PROPERTIES LABELS apps TIMEOUT 300)
endif()

# hvs-bench: a short smoke run in JSON and ratios.py on it (exit status only; timings are never asserted).
if(TARGET hvs-bench)
  add_test(NAME app.hvs-bench
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:hvs-bench> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke
            -DPYTHON=/usr/bin/python3 -DRATIOS=${PROJECT_SOURCE_DIR}/apps/hvs-bench/ratios.py
            -P ${PROJECT_SOURCE_DIR}/apps/hvs-bench/smoke.cmake)
  set_tests_properties(app.hvs-bench PROPERTIES LABELS app TIMEOUT 120)
endif()

# hvs-campaign: a small campaign's summary against its runs.csv, threads and shards byte for byte, a failure replayed
# by hvs-servo byte for byte, the envelope's refusals; the envelope's schema is the table's.
if(TARGET hvs-campaign)
  add_test(NAME apps.campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_app.sh
                                      $<TARGET_FILE:hvs-campaign> $<TARGET_FILE:hvs-servo>
                                      ${CMAKE_CURRENT_BINARY_DIR}/apps_campaign)
  set_tests_properties(apps.campaign PROPERTIES LABELS apps TIMEOUT 1200)
  add_test(NAME campaign.schema
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hvs-campaign> -DKIND=schema -DREGEN_TARGET=envelope-schema
            -DFILE=${PROJECT_SOURCE_DIR}/data/lab-envelope.schema.json -DWORK=${CMAKE_CURRENT_BINARY_DIR}/campaign_schema
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_generated.cmake)
  set_tests_properties(campaign.schema PROPERTIES LABELS apps)
endif()

# hvs-sweep: threads, shards and merge give the same CSV byte for byte; bad options and merge inputs exit 2.
if(TARGET hvs-sweep)
  add_test(NAME apps.sweep
    COMMAND ${CMAKE_COMMAND} -DSWEEP=$<TARGET_FILE:hvs-sweep> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/apps_sweep -DPLOT=ON
            -DDATA=${PROJECT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_app.cmake)
  set_tests_properties(apps.sweep PROPERTIES LABELS apps TIMEOUT 600)
  # A part killed by SIGTERM / SIGINT writes nothing and leaves no temporary file; running it again completes the merge.
  add_test(NAME apps.sweep_signal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_signal.sh
                                          $<TARGET_FILE:hvs-sweep> ${CMAKE_CURRENT_BINARY_DIR}/apps_sweep_signal)
  set_tests_properties(apps.sweep_signal PROPERTIES LABELS apps TIMEOUT 300)
  # The README's GNU parallel line on a small sweep, merged: the unsharded CSV byte for byte.
  add_test(NAME apps.sweep_parallel COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_parallel.sh
                                            $<TARGET_FILE:hvs-sweep> ${CMAKE_CURRENT_BINARY_DIR}/apps_sweep_parallel)
  set_tests_properties(apps.sweep_parallel PROPERTIES LABELS apps TIMEOUT 300 SKIP_RETURN_CODE 77)
  # A one-node Slurm cluster (munged, slurmctld, slurmd of its own) runs apps/hvs-sweep/slurm/ on a 4-task sweep.
  add_test(NAME cluster.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm_cluster.sh $<TARGET_FILE:hvs-sweep>
                                      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cluster_slurm)
  set_tests_properties(cluster.slurm PROPERTIES LABELS cluster TIMEOUT 1200 SKIP_RETURN_CODE 77)
  # Progress of hvs-sweep and hvs-fig2 on a terminal (script(1)), redirected and --quiet; the same files.
  if(TARGET hvs-fig2)
    add_test(NAME apps.progress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_progress.sh $<TARGET_FILE:hvs-sweep>
                                        $<TARGET_FILE:hvs-fig2> ${CMAKE_CURRENT_BINARY_DIR}/apps_progress)
    set_tests_properties(apps.progress PROPERTIES LABELS apps TIMEOUT 600)
  endif()
  set(hvs_bad_sweep
    "radii|--radii-mm,1,--radii-mm,-1|^hvs-sweep: --radii-mm: each radius must be a finite number >= 0, got -1$"
    "radii_text|--radii-mm,abc|--radii-mm"
    "angles|--angles-deg,180|--angles-deg: each angle must be a finite number in .0, 180., got 180"
    "laws|--laws,D,--laws,X|--laws: unknown law 'X'"
    "poses|--poses,0|--poses: must be an integer in .1, 1000000., got 0"
    "too_many_runs|--poses,1000000,--seeds,1000000|--poses, --seeds: the sweep would have 1.2e.13 runs .1 shells x 1000000 poses x 1000000 seeds x 12 laws., more than 100000000"
    "seeds|--seeds,0|--seeds: must be an integer in .1, 1000000., got 0"
    "threads|--threads,0|--threads: must be an integer in .1, 1024., got 0"
    "threads_text|--threads,two|--threads: must be an integer in .1, 1024., got two"
    "early_and_full|--stop-early,--full-length|--stop-early and --full-length exclude each other, got both"
    "poses_hex|--poses,0x4|--poses: must be an integer in .1, 1000000., got 0x4"
    "max_iterations_text|--max-iterations,1e3|--max-iterations: must be an integer >= 1, got 1e3"
    "iterations|--max-iterations,0|--max-iterations: must be an integer >= 1, got 0"
    "shard|--shard,4/3|--shard: expected i/n with 1 <= i <= n, got '4/3'"
    "noise|--noise-px,-1|--noise-px: must be a finite number >= 0, got -1"
    "tolerance|--t-tol-mm,0|--t-tol-mm: must be a finite number > 0, got 0")
  hvs_bad_option_cases(sweep hvs-sweep ${hvs_bad_sweep})
endif()

# ViSP's recorded sequences (Debian's visp-images-data): the folder that holds cube/, as ViSP's VISP_INPUT_IMAGE_PATH.
# Without it the real-frame tests (test_dot_tracker, python.dot_tracker) report Skipped, with the reason.
set(HALLEYVS_VISP_IMAGES_DIR /usr/share/visp-images-data/ViSP-images CACHE PATH
    "ViSP's test images (visp-images-data): the folder that holds cube/")
if(NOT EXISTS ${HALLEYVS_VISP_IMAGES_DIR}/cube/image.0000.pgm)
  message(STATUS "halleyvs: no ${HALLEYVS_VISP_IMAGES_DIR}/cube: test_dot_tracker's real-frame tests will be skipped "
                 "(cmake/install-deps.sh installs visp-images-data)")
endif()
# ViSP's Klimt.pgm there: the picture beyond the card of issue 44's tests (skipped, saying so, without it).
foreach(t test_gray_level_centroid test_image_sensor test_scenario_keys)
  target_compile_definitions(${t} PRIVATE HVS_VISP_IMAGES_DIR="${HALLEYVS_VISP_IMAGES_DIR}")
endforeach()

# The Python package (pytest, label python), when the module is built.
if(HALLEYVS_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The calibration study (apps/studies/calibration_study.cpp, issue 36): a quick subset, its table on stdout and its
# files in its folder; an unknown condition refused with the list, nothing written.
if(TARGET calibration_study)
  add_test(NAME study.calibration.smoke
    COMMAND $<TARGET_FILE:calibration_study> --output-dir ${CMAKE_CURRENT_BINARY_DIR}/calibration_study --seeds 2
            --conditions focal+1,delay1,declared-per-frame --quiet)
  set_tests_properties(study.calibration.smoke PROPERTIES LABELS app TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "[|] focal[+]1 [|] px, py [+]1 % [|] camera.px, py [|] [0-2]/2 [|].*[|] delay1 [|].*[|] declared-per-frame [|].*wrote .*/calibration.csv, calibration.md and runs.csv")
  hvs_bad_input(study.calibration_condition calibration_study
                "^calibration_study: --conditions: unknown condition 'focal[+]3' [(]expected focal-2, .*, declared-per-frame[)]$"
                "--conditions,focal+3,--output-dir,@WORK@")
endif()

# The fuzz targets' corpora replayed (fuzz.replay.*); the fuzzing itself is tests/run.sh --fuzz SECONDS.
add_subdirectory(fuzz)

# hvs::DotTracker on ViSP's recorded cube sequence (HALLEYVS_VISP_IMAGES_DIR above), linked with halleyvs::core alone.
add_executable(test_dot_tracker test_dot_tracker.cpp)
target_link_libraries(test_dot_tracker PRIVATE halleyvs::core GTest::gtest GTest::gtest_main halleyvs_warnings)
target_compile_definitions(test_dot_tracker PRIVATE HVS_VISP_IMAGES_DIR="${HALLEYVS_VISP_IMAGES_DIR}")
gtest_discover_tests(test_dot_tracker DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Its partial frames (a dot hidden, every dot hidden, a decoy, lost_frames) on the same frames, painted.
add_executable(test_dot_tracker_occlusion test_dot_tracker_occlusion.cpp)
target_link_libraries(test_dot_tracker_occlusion PRIVATE halleyvs::core GTest::gtest GTest::gtest_main halleyvs_warnings)
target_compile_definitions(test_dot_tracker_occlusion PRIVATE HVS_VISP_IMAGES_DIR="${HALLEYVS_VISP_IMAGES_DIR}")
gtest_discover_tests(test_dot_tracker_occlusion DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# "Never worse than vpDot2" (issue 35): plain vpDot2 and hvs::DotTracker on ViSP's recorded dot sequences at frame
# steps 1 to 8 (tests/sequence_check.h, shared with apps/studies/sequence_study); halleyvs::core alone.
add_executable(test_sequence_check test_sequence_check.cpp)
target_link_libraries(test_sequence_check PRIVATE halleyvs::core GTest::gtest GTest::gtest_main halleyvs_warnings)
target_compile_definitions(test_sequence_check PRIVATE HVS_VISP_IMAGES_DIR="${HALLEYVS_VISP_IMAGES_DIR}")
gtest_discover_tests(test_sequence_check DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
