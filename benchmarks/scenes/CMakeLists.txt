# The measurements behind scenes/pour_water.json's numbers (a plain program, not a benchmark).
add_executable(pour_water_study pour_water_study.cpp)
target_link_libraries(pour_water_study PRIVATE decant_plugin_host)
add_dependencies(pour_water_study decant_move_pourer decant_pour)
