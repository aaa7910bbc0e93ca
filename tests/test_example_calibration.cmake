# hvs-lab-simulator's calibration errors (issue 36): --focal-error, --u0-error, --v0-error, --encoder-delay,
# --lag-per-frame and --odometry declared. Runs EXE in an empty WORK folder:
#   - each bad value exits non-zero with one line naming the value (or the missing condition), and writes nothing;
#   - one short run per option, whose log says the option took effect: the camera the task was told (px, u0, v0 from
#     the option), the measured pose's delay and the frames that reached the task (30 exposed, ceil(D) of them still
#     on their way; a negative D, the pose older than its frame: all of them), the dynamics told and the lag applied
#     once per frame.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(expect_refused pattern)
  execute_process(COMMAND ${EXE} ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit 0, expected a refusal\n${out}${err}")
  endif()
  if(NOT "${err}" MATCHES "${pattern}")
    message(FATAL_ERROR "${ARGN}: the error does not match '${pattern}':\n${err}")
  endif()
  file(GLOB written ${WORK}/*)
  if(written)
    message(FATAL_ERROR "${ARGN}: wrote ${written}")
  endif()
  message("refused as expected: ${ARGN}: ${err}")
endfunction()

expect_refused("--focal-error: Value 60 not in range" --focal-error 60)
expect_refused("--focal-error: Value abc" --focal-error abc)
expect_refused("--u0-error: Value 150 not in range" --u0-error 150)
expect_refused("--v0-error: Value -101 not in range" --v0-error -101)
expect_refused("--encoder-delay: Value -25.5 not in range" --encoder-delay -25.5 --odometry measured)
expect_refused("--encoder-delay 1: it delays the measured pose .*--odometry is commanded" --encoder-delay 1 --odometry commanded)
expect_refused("--encoder-delay 0.5: not implemented for --robot viper850" --encoder-delay 0.5 --robot viper850)
expect_refused("--lag-per-frame: the robot has no lag" --lag-per-frame)
expect_refused("--odometry: bogus not in" --odometry bogus)

function(expect_run)
  cmake_parse_arguments(R "" "" "ARGS;MATCH" ${ARGN})
  execute_process(COMMAND ${EXE} ${R_ARGS} --iterations 30 WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${R_ARGS}:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${R_ARGS}: exit ${rc}")
  endif()
  foreach(pattern ${R_MATCH})
    if(NOT "${out}" MATCHES "${pattern}")
      message(FATAL_ERROR "${R_ARGS}: the log does not match '${pattern}'")
    endif()
  endforeach()
  file(GLOB written ${WORK}/*)
  if(written)
    message(FATAL_ERROR "${R_ARGS}: wrote ${written}")
  endif()
endfunction()

expect_run(ARGS --focal-error 1 --u0-error 5 --v0-error -5
           MATCH "camera told: px 808 py 808 u0 325 v0 235; true: px 800 py 800 u0 320 v0 240 \\(focal error 1 %")
expect_run(ARGS --focal-error -2 MATCH "camera told: px 784 py 784 u0 320 v0 240;")
expect_run(ARGS --odometry measured --encoder-delay 0.5
           MATCH "measured pose: read 0.5 frames \\(20 ms\\) after each frame's exposure, told 0; the frames reach the task 1 frames after their exposure \\(29 of 30 frames given\\)")
expect_run(ARGS --odometry measured --encoder-delay 2
           MATCH "read 2 frames \\(80 ms\\) after .*\\(28 of 30 frames given\\)")
expect_run(ARGS --odometry measured MATCH "read 0 frames \\(0 ms\\) after .* 0 frames after their exposure \\(30 of 30")
expect_run(ARGS --odometry measured --encoder-delay -1.5
           MATCH "measured pose: read 1.5 frames \\(60 ms\\) before each frame's exposure, told 0; the frames reach the task 0 frames after their exposure \\(30 of 30 frames given\\)")
expect_run(ARGS --odometry declared --latency 3 --lag 0.1 --lag-per-frame
           MATCH "measured pose: not given" "dynamics told: latency 3 frames, lag 0.1 s; true: latency 3 frames, lag 0.1 s applied once per frame")
expect_run(ARGS --latency 3 --lag 0.1 MATCH "dynamics told: none \\(measured\\); true: latency 3 frames, lag 0.1 s applied continuously")
