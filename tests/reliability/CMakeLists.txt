# Hostile input: every reproducer of a crash, an unbounded allocation or a silent wrap-around,
# each refused before any work with exit 2 and a message naming the file and the field;
# the output-folder lock; plugin search failures.
decant_add_test(reliability_tests
  input_file_test.cpp
  scene_limits_test.cpp
  frame_limits_test.cpp
  table_limits_test.cpp
  plugin_search_test.cpp
  config_limits_test.cpp
  output_lock_test.cpp
  forged_model_test.cpp
  snapshot_limits_test.cpp
  progress_file_test.cpp
  simd_path_test.cpp
)
target_link_libraries(reliability_tests PRIVATE decant_planners decant_models nlohmann_json::nlohmann_json)
if(DECANT_MPI)  # the SIMD path agreed by MPI ranks (simd_path_test.cpp)
  target_compile_definitions(reliability_tests PRIVATE DECANT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(reliability_tests decant decant_move_pourer decant_pour decant_tasks decant_kinematic decant_random_forest
                 decant_gaussian_process)

# Libraries that crash, exit or hang while loading, each in its own folder (never on the
# default search path): the plugin probe's reproducers.
foreach(hostile crash_in_constructor exit_in_register spin_in_register)
  add_library(${hostile} MODULE hostile_plugins/${hostile}.cpp)
  target_link_libraries(${hostile} PRIVATE decant_plugin_sdk)
  set_target_properties(${hostile} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                        "${CMAKE_CURRENT_BINARY_DIR}/hostile_plugins/${hostile}" CXX_VISIBILITY_PRESET hidden)
  add_dependencies(reliability_tests ${hostile})
endforeach()
