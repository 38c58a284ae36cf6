add_library(decant_cli STATIC cli.cpp)
target_link_libraries(decant_cli PUBLIC decant_options)

# One source file per group of subcommands, each owned by the module it drives.
add_executable(decant
  main.cpp
  input_errors.cpp
  output_paths.cpp
  scene_input.cpp
  plugin_options.cpp
  simulate_command.cpp
  plugin_commands.cpp
  ml_command.cpp
  render_command.cpp
  plan_commands.cpp
  experiment_figures.cpp
)
target_compile_definitions(decant PRIVATE DECANT_VERSION="${PROJECT_VERSION}")
target_link_libraries(decant PRIVATE decant_cli decant_engine decant_plugin_host decant_models decant_render
                                     decant_planners)
install(TARGETS decant RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
