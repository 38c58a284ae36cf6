decant_add_test(engine_tests geometry_test.cpp fluid_test.cpp scene_test.cpp io_test.cpp)
target_link_libraries(engine_tests PRIVATE decant_engine)
add_dependencies(engine_tests decant)
