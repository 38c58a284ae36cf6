# Skill plugins, one folder each.
add_subdirectory(move_pourer)
add_subdirectory(pour)

# The kinematic models are registered by models/CMakeLists.txt; until it adds them, build
# them from here so the built-in plugin folder always has the MovePourer model.
if(NOT TARGET decant_kinematic)
  add_subdirectory(${PROJECT_SOURCE_DIR}/models/kinematic ${PROJECT_BINARY_DIR}/models/kinematic)
endif()
