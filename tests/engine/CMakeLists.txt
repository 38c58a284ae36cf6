decant_add_test(engine_tests geometry_test.cpp fluid_test.cpp scene_test.cpp io_test.cpp)
target_link_libraries(engine_tests PRIVATE decant_engine)
add_dependencies(engine_tests decant)
# Snapshots: exact save and restore of the engine state, through the library and the CLI.
decant_add_test(snapshot_tests snapshot_test.cpp)
target_link_libraries(snapshot_tests PRIVATE decant_engine)
add_dependencies(snapshot_tests decant decant_move_pourer)
