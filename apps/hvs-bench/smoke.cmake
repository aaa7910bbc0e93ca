# ctest driver of hvs-bench: one short run of a few benchmarks in JSON, then ratios.py on it. Checks only
# that both run (exit status 0) and that the JSON names the benchmarks run; never a timing.
# Arguments: -DBENCH=<hvs-bench> -DWORK=<folder> [-DPYTHON=/usr/bin/python3 -DRATIOS=<ratios.py>]
cmake_minimum_required(VERSION 3.16)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(
  COMMAND ${BENCH} --benchmark_min_time=0.01 --benchmark_format=json
          "--benchmark_filter=BM_Law/(C|Ki)/|BM_vpServo/C/|BM_PointHessians|BM_Pose|BM_LoopIteration/Ki/"
  RESULT_VARIABLE rc OUTPUT_FILE ${WORK}/bench.json ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hvs-bench failed (${rc}):\n${err}")
endif()
file(READ ${WORK}/bench.json json)
foreach(name BM_Law/C/initial BM_Law/Ki/desired BM_vpServo/C/desired BM_PointHessians BM_Pose
             BM_LoopIteration/Ki/true BM_LoopIteration/Ki/pose BM_LoopIteration/Ki/circle
             BM_LoopIteration/Ki/image)
  string(FIND "${json}" "\"name\": \"${name}\"" pos)
  if(pos LESS 0)
    message(FATAL_ERROR "${name} is missing from the JSON output:\n${json}")
  endif()
endforeach()
if(json MATCHES "\"error_occurred\": true")
  message(FATAL_ERROR "a benchmark reported an error:\n${json}")
endif()
if(PYTHON AND RATIOS AND EXISTS ${PYTHON})
  execute_process(COMMAND ${PYTHON} ${RATIOS} ${WORK}/bench.json RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ratios.py failed (${rc}):\n${out}\n${err}")
  endif()
  message("${out}")
endif()
