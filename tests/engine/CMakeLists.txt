decant_add_test(engine_tests geometry_test.cpp cell_grid_test.cpp fluid_test.cpp scene_test.cpp io_test.cpp
                golden_hash_test.cpp)
target_link_libraries(engine_tests PRIVATE decant_engine)
# The golden hashes are stored per compiler, build type and sanitizer (tests/README.md).
if(DECANT_SANITIZE)
  set(decant_golden_sanitizer " asan+ubsan")
elseif(DECANT_TSAN)
  set(decant_golden_sanitizer " tsan")
endif()
string(REGEX MATCH "^[0-9]+" decant_golden_compiler_major "${CMAKE_CXX_COMPILER_VERSION}")
string(TOLOWER "${CMAKE_CXX_COMPILER_ID}" decant_golden_compiler)
string(REPLACE "gnu" "gcc" decant_golden_compiler "${decant_golden_compiler}")
set_source_files_properties(golden_hash_test.cpp PROPERTIES COMPILE_DEFINITIONS
  "DECANT_GOLDEN_BUILD=\"${decant_golden_compiler}-${decant_golden_compiler_major} ${CMAKE_BUILD_TYPE}${decant_golden_sanitizer}\"")
add_dependencies(engine_tests decant)
# Its own binary: it replaces the global operator new to count allocations.
decant_add_test(engine_allocation_tests allocation_test.cpp)
target_link_libraries(engine_allocation_tests PRIVATE decant_engine)
# Snapshots: exact save and restore of the engine state, through the library and the CLI.
decant_add_test(snapshot_tests snapshot_test.cpp)
target_link_libraries(snapshot_tests PRIVATE decant_engine)
add_dependencies(snapshot_tests decant decant_move_pourer)

# The physics validation cases (engine/validation.hpp): labelled, so that a run can pick
# them (ctest -L validation) or leave them out.
decant_add_test(water_validation_tests water_validation_test.cpp)
target_link_libraries(water_validation_tests PRIVATE decant_engine)
# Every solver setting at the ends of its documented range and inside it, on the shipped
# scene: accepted values step without an exception or a non-finite particle.
decant_add_test(setting_range_tests setting_ranges_test.cpp)
target_link_libraries(setting_range_tests PRIVATE decant_engine)
# The one hash and the portable random draws: pinned values, and the draws libstdc++'s
# distributions gave (the goal seeds' task codes come from the planners).
decant_add_test(determinism_tests hash_test.cpp portable_random_test.cpp)
target_link_libraries(determinism_tests PRIVATE decant_planners)
