cmake_minimum_required(VERSION 3.25)
project(shake_skill LANGUAGES CXX)

find_package(Decant CONFIG REQUIRED)

add_library(shake MODULE shake.cpp)
target_link_libraries(shake PRIVATE Decant::plugin)
set_target_properties(shake PROPERTIES PREFIX "")  # shake.so
