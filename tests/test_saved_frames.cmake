# hvs-lab-simulator --save-frames, headless: runs EXE with ARGS (a comma-separated list), --iterations ITERATIONS
# and --save-frames
# WORK/frames --save-every EVERY, then CHECK (check_saved_frames) on what it wrote, with the iterations, saved frames
# and fallbacks it printed. Also: nothing but WORK/frames is written, and a symbolic link in the folder named as a
# frame is refused (exit 1, its target untouched).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
string(REPLACE "," ";" args "${ARGS}")
execute_process(COMMAND ${EXE} ${args} --iterations ${ITERATIONS} --save-frames ${WORK}/frames --save-every ${EVERY}
                WORKING_DIRECTORY ${WORK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit ${rc}")
endif()
if(NOT out MATCHES "after ([0-9]+) iterations")
  message(FATAL_ERROR "no iteration count printed")
endif()
set(iterations ${CMAKE_MATCH_1})
if(NOT out MATCHES "saved ([0-9]+) frames to ")
  message(FATAL_ERROR "no saved-frame count printed")
endif()
set(saved ${CMAKE_MATCH_1})
if(NOT out MATCHES "tracker: [0-9]+ re-detections, ([0-9]+) centroids kept")
  message(FATAL_ERROR "no fallback count printed")
endif()
set(fallbacks ${CMAKE_MATCH_1})
if(DEFINED EXPECT_SAVED AND NOT saved EQUAL EXPECT_SAVED)
  message(FATAL_ERROR "saved ${saved} frames, expected ${EXPECT_SAVED}")
endif()
if(DEFINED MIN_FALLBACKS AND fallbacks LESS MIN_FALLBACKS)
  message(FATAL_ERROR "${fallbacks} fallbacks, expected at least ${MIN_FALLBACKS} (the scene should exercise them)")
endif()
file(GLOB written RELATIVE ${WORK} ${WORK}/*)
if(NOT written STREQUAL "frames")
  message(FATAL_ERROR "wrote outside the frames' folder: ${written}")
endif()
execute_process(COMMAND ${CHECK} ${WORK}/frames ${EVERY} ${iterations} ${saved} ${fallbacks} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_saved_frames failed")
endif()

# A link in the folder where a frame goes: refused, naming it; what it points to is not written.
file(REMOVE_RECURSE ${WORK}/frames)
file(MAKE_DIRECTORY ${WORK}/frames)
file(WRITE ${WORK}/outside.txt "untouched")
file(CREATE_LINK ${WORK}/outside.txt ${WORK}/frames/frame-00000.png SYMBOLIC)
execute_process(COMMAND ${EXE} ${args} --iterations 2 --save-frames ${WORK}/frames --save-every ${EVERY}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${WORK}/outside.txt kept)
if(NOT rc EQUAL 1 OR NOT err MATCHES "frame-00000.png: exists and is not a regular file; not replaced" OR
   NOT kept STREQUAL "untouched")
  message(FATAL_ERROR "a link in the folder: exit ${rc}, '${err}', its target '${kept}'")
endif()
