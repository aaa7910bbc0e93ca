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
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d) # cv::solveP3P, cv::moments (private to the library)
find_package(nlohmann_json 3 REQUIRED)                  # scenario files (private to the library)
if(HALLEYVS_BUILD_APPS OR HALLEYVS_FUZZ)
  find_package(CLI11 REQUIRED)                          # app options
endif()

# The Python module (src/python), on by default when pybind11 and Debian's python3 are found. Never in sanitized or
# fuzz builds: an extension built with ASan cannot be imported by the uninstrumented /usr/bin/python3 (ASan must be
# the first library loaded), so there the module and its tests (label python) are left out, with a message.
# Debian's own interpreter, not whatever python3 comes first on PATH: pass -DPython3_EXECUTABLE=... to change it.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for (Debian's own)")
if(HALLEYVS_SANITIZE OR HALLEYVS_FUZZ)
  message(STATUS "halleyvs: no Python module in a sanitized or fuzz build (an ASan extension cannot be imported by "
                 "the uninstrumented python3); its tests (label python) are skipped")
  set(HALLEYVS_BUILD_PYTHON OFF)
else()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT pybind11_FOUND)
    message(STATUS "halleyvs: pybind11 or the Python headers not found: the Python module and its tests are skipped "
                   "(cmake/install-deps.sh installs pybind11-dev)")
  endif()
  option(HALLEYVS_BUILD_PYTHON "Build the Python module halleyvs (pybind11, numpy)" ${pybind11_FOUND})
  if(HALLEYVS_BUILD_PYTHON AND NOT pybind11_FOUND)
    message(FATAL_ERROR "HALLEYVS_BUILD_PYTHON is ON but pybind11 (pybind11-dev) or the Python headers were not found")
  endif()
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
if(HALLEYVS_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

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
