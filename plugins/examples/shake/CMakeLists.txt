cmake_minimum_required(VERSION 3.25)
project(tilt_skill LANGUAGES CXX)

find_package(Decant CONFIG REQUIRED)

add_library(tilt MODULE tilt.cpp)
target_link_libraries(tilt PRIVATE Decant::plugin)
set_target_properties(tilt PROPERTIES PREFIX "")  # tilt.so
