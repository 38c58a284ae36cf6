# Skill plugins, one folder each (the SDK example in examples/ is built out of tree).
add_subdirectory(move_pourer)
add_subdirectory(pour)
