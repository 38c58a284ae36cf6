# The plugin SDK: the C ABI header and its C++ helpers (header-only, installed).
add_library(decant_plugin_sdk INTERFACE)
target_include_directories(decant_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>  # engine/atomic_file.hpp
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/decant>)
# Installed plugins are compiled with hidden visibility, like the in-tree ones (the inline
# flag is C++ only: a C plugin gets just -fvisibility=hidden).
target_compile_options(decant_plugin_sdk INTERFACE
  $<INSTALL_INTERFACE:-fvisibility=hidden;$<$<COMPILE_LANGUAGE:CXX>:-fvisibility-inlines-hidden>>)
target_compile_features(decant_plugin_sdk INTERFACE cxx_std_20)
set_target_properties(decant_plugin_sdk PROPERTIES EXPORT_NAME plugin)

# The host: loads plugin libraries and runs skills in the engine (used by the planner and
# the command line; never links a plugin).
add_library(decant_plugin_host
  effect_model.cpp
  load_probe.cpp
  plugin_error.cpp
  registry.cpp
  scene_info.cpp
  skill.cpp
  skill_runner.cpp
  task_type.cpp
)
file(RELATIVE_PATH decant_plugin_dir_from_bindir "/${CMAKE_INSTALL_BINDIR}" "/${DECANT_PLUGIN_SUBDIR}")
target_compile_definitions(decant_plugin_host PRIVATE DECANT_PLUGIN_DIR_FROM_BINDIR="${decant_plugin_dir_from_bindir}")
target_link_libraries(decant_plugin_host PUBLIC decant_engine decant_plugin_sdk PRIVATE ${CMAKE_DL_LIBS})
