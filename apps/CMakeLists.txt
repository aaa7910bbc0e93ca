# One folder per app; each app has a ctest smoke run (tests/CMakeLists.txt).
add_subdirectory(hvs-servo)
add_subdirectory(servo-loop-example)
add_subdirectory(hvs-fig2)
add_subdirectory(hvs-sweep)
if(HALLEYVS_BUILD_BENCHMARKS)
  add_subdirectory(hvs-bench)
endif()
