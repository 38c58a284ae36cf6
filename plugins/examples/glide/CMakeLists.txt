cmake_minimum_required(VERSION 3.25)
project(glide_plugin LANGUAGES CXX)

find_package(Decant CONFIG REQUIRED)

add_library(glide MODULE glide.cpp)
target_link_libraries(glide PRIVATE Decant::plugin)
set_target_properties(glide PROPERTIES PREFIX "")  # glide.so
