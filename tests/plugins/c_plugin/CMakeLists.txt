# A plugin written in C, built against the installed SDK as an author would (the test
# suite builds it with -Werror: linking Decant::plugin must add no C++-only flag).
cmake_minimum_required(VERSION 3.25)
project(c_plugin LANGUAGES C)

find_package(Decant CONFIG REQUIRED)

add_library(old_layout MODULE ../old_layout/old_layout.c)
target_link_libraries(old_layout PRIVATE Decant::plugin)
set_target_properties(old_layout PROPERTIES PREFIX "")
