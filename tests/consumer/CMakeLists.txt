# A downstream ViSP servo program that links the *installed* halleyvs, the way a user's project does.
cmake_minimum_required(VERSION 3.16)
project(halleyvs_consumer LANGUAGES CXX)

find_package(halleyvs 0.1 CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE halleyvs::halleyvs)
