# hvs-bench: Google Benchmark of the laws, vpServo, the point features, the pose filter and the closed loop.
# Built with the project, not installed; ctest runs it only as a short smoke test (tests/CMakeLists.txt).
find_package(benchmark REQUIRED)   # Debian: libbenchmark-dev
add_executable(hvs-bench main.cpp)
target_link_libraries(hvs-bench PRIVATE halleyvs::halleyvs benchmark::benchmark halleyvs_warnings)
