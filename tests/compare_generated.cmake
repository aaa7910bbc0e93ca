# ctest driver: a file generated from the table of scenario keys must equal its checked-in copy.
# Arguments: -DEXE=<hvs-scenario-reference> -DKIND=<schema|page> -DFILE=<the checked-in file> -DWORK=<folder>
# [-DREGEN_TARGET=<the build target that regenerates it>, default scenario-reference]
cmake_minimum_required(VERSION 3.16)
if(NOT REGEN_TARGET)
  set(REGEN_TARGET scenario-reference)
endif()
file(MAKE_DIRECTORY ${WORK})
set(fresh ${WORK}/${KIND}.generated)
execute_process(COMMAND ${EXE} ${KIND} ${fresh} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} ${KIND} exited with ${rc}")
endif()
execute_process(COMMAND diff -u ${FILE} ${fresh} RESULT_VARIABLE differ OUTPUT_VARIABLE diff)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "${FILE} is not what the table of keys gives (regenerate it: cmake --build build --target "
                      "${REGEN_TARGET}):\n${diff}")
endif()
message("ok: ${FILE} is the table's")
