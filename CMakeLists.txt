cmake_minimum_required(VERSION 3.16)
project(halleyvs VERSION 0.1.0 DESCRIPTION "Second-order (Halley) image-based visual servoing on ViSP" LANGUAGES CXX)

option(HALLEYVS_BUILD_TESTS "Build the ctest suite" ON)
option(HALLEYVS_BUILD_APPS "Build the experiment apps" ON)
option(HALLEYVS_BUILD_BENCHMARKS "Build hvs-bench (Google Benchmark; needs HALLEYVS_BUILD_APPS, not installed)" ON)
option(HALLEYVS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HALLEYVS_FUZZ "Build the library and the libFuzzer targets of tests/fuzz (clang; ASan + UBSan) only" OFF)
option(BUILD_SHARED_LIBS "Build halleyvs as a shared library" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON) # build/compile_commands.json, for clang-tidy (.ci/lint)

include(GNUInstallDirs)
# Installed apps find the installed library.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(VISP REQUIRED visp_core visp_vs visp_robot visp_vision visp_visual_features visp_blob)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)   # cv::solveP3P (private to the library)
find_package(nlohmann_json 3 REQUIRED)                  # scenario files (private to the library)
if(HALLEYVS_BUILD_APPS OR HALLEYVS_FUZZ)
  find_package(CLI11 REQUIRED)                          # app options
endif()

# Warnings and sanitizers apply to the project's own targets only.
add_library(halleyvs_warnings INTERFACE)
target_compile_options(halleyvs_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(HALLEYVS_SANITIZE)
  target_compile_options(halleyvs_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                     -fno-sanitize-recover=undefined)
  target_link_options(halleyvs_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(HALLEYVS_FUZZ) # the library instrumented for libFuzzer's coverage; tests/fuzz links the fuzzer itself
  target_compile_options(halleyvs_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                     -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(halleyvs_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)

if(HALLEYVS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(HALLEYVS_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(HALLEYVS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/packaging.cmake)
include(cmake/doc.cmake)
