# Tests of the plugin host, the skill plugins, the kinematic models, the CLI and the SDK.

# Deliberately broken plugins for the handshake tests. They live in the test build folder
# (tests/plugins/broken), never in the built-in plugin folder.
function(decant_add_broken_plugin target)
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE decant_plugin_sdk decant_options)
  set_target_properties(${target} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/broken"
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()
decant_add_broken_plugin(old_abi_version broken/old_abi_version.cpp)
decant_add_broken_plugin(no_entry_point broken/no_entry_point.cpp)
decant_add_broken_plugin(small_struct broken/small_struct.cpp)
decant_add_broken_plugin(duplicate_a broken/duplicate_skill.cpp)
decant_add_broken_plugin(duplicate_b broken/duplicate_skill.cpp)
decant_add_broken_plugin(register_throws broken/register_throws.cpp)
decant_add_broken_plugin(misbehaving broken/misbehaving.cpp)
# A C plugin of the first ABI-1 struct layout (the host must still load and run it).
decant_add_broken_plugin(old_layout old_layout/old_layout.c)
set(decant_builtin_plugins decant_move_pourer decant_pour decant_tasks decant_kinematic)

decant_add_test(test_plugin_host test_handshake.cpp test_model_instance.cpp test_abi_growth.cpp
                test_container_roles.cpp task_plugins_test.cpp)
target_link_libraries(test_plugin_host PRIVATE decant_plugin_host)
add_dependencies(test_plugin_host old_abi_version no_entry_point small_struct duplicate_a duplicate_b
                 register_throws misbehaving old_layout ${decant_builtin_plugins})

# The SDK's compile-time check of constant parameter bounds: bad bounds must not compile
# (with the SDK's message), good ones must.
set(decant_sdk_compile ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
    -I${PROJECT_SOURCE_DIR}/engine/plugin ${CMAKE_CURRENT_SOURCE_DIR}/compile_checks/param_bounds.cpp)
add_test(NAME SdkCompileCheck.BadConstantBoundsDoNotCompile COMMAND ${decant_sdk_compile} -DDECANT_BAD_BOUNDS)
set_tests_properties(SdkCompileCheck.BadConstantBoundsDoNotCompile PROPERTIES
                     PASS_REGULAR_EXPRESSION "finite bounds with lower <= upper")
add_test(NAME SdkCompileCheck.GoodConstantBoundsCompile COMMAND ${decant_sdk_compile})

decant_add_test(test_skill_plugins test_move_pourer.cpp test_pour.cpp test_kinematic_model.cpp)
target_link_libraries(test_skill_plugins PRIVATE decant_plugin_host)
add_dependencies(test_skill_plugins ${decant_builtin_plugins})

decant_add_test(test_plugin_cli test_plugin_cli.cpp)
target_link_libraries(test_plugin_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_plugin_cli decant ${decant_builtin_plugins})

# Installs the build into a temporary prefix and builds plugins/examples/shake, glide and a C
# plugin against it as separate CMake projects (tests named SdkOutOfTree.*; about 40 s).
decant_add_test(test_sdk_out_of_tree test_sdk_out_of_tree.cpp)
target_link_libraries(test_sdk_out_of_tree PRIVATE decant_engine)
target_compile_definitions(test_sdk_out_of_tree PRIVATE DECANT_CMAKE_COMMAND="${CMAKE_COMMAND}"
                           DECANT_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
add_dependencies(test_sdk_out_of_tree decant ${decant_builtin_plugins})

decant_add_test(test_planner_skills test_planner_skills.cpp)
target_link_libraries(test_planner_skills PRIVATE decant_planners)
add_dependencies(test_planner_skills ${decant_builtin_plugins})
