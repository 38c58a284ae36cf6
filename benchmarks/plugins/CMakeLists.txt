# Cost of going through the plugin host: callbacks, batched predictions, closed-loop runs.
add_executable(plugin_benchmarks plugin_benchmarks.cpp)
target_link_libraries(plugin_benchmarks PRIVATE decant_plugin_host benchmark::benchmark)
add_dependencies(plugin_benchmarks decant_move_pourer decant_pour decant_kinematic)
