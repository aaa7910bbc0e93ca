# A robot program that links the *installed* halleyvs::core alone: hvs::ReachTask in its own loop, no simulation.
cmake_minimum_required(VERSION 3.16)
project(halleyvs_consumer_core LANGUAGES CXX)

find_package(halleyvs 0.1 CONFIG REQUIRED)

# The core's interface names neither the simulation nor nlohmann-json.
get_target_property(core_links halleyvs::core INTERFACE_LINK_LIBRARIES)
if(core_links MATCHES "simulation|nlohmann")
  message(FATAL_ERROR "halleyvs::core links ${core_links}")
endif()

add_executable(consumer_core main.cpp)
target_link_libraries(consumer_core PRIVATE halleyvs::core)
