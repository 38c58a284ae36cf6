find_package(PNG REQUIRED)  # the plot tests decode the PNGs they write
decant_add_test(planner_tests search_test.cpp experiment_test.cpp plot_test.cpp diagnostics_test.cpp)
target_link_libraries(planner_tests PRIVATE decant_planners PNG::PNG)
# The experiment tests load the built plugins.
add_dependencies(planner_tests decant_move_pourer decant_pour decant_kinematic decant_random_forest
                 decant_gaussian_process)
