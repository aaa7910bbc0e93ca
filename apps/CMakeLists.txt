# One folder per app; each app has a ctest smoke run (tests/CMakeLists.txt).
add_subdirectory(servo-loop-example)
