# The shipped scenes against the reference facts they are built from (scenes/README.md).
decant_add_test(scene_fact_tests pour_water_test.cpp)
target_link_libraries(scene_fact_tests PRIVATE decant_engine)
