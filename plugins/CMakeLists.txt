# Skill and task plugins, one folder each (the SDK examples in examples/ are built out of tree).
add_subdirectory(move_pourer)
add_subdirectory(pour)
add_subdirectory(tasks)
