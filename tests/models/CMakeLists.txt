# Tests of the learned models (random forest, Gaussian process, model files, plugins,
# `decant ml`); the scikit-learn cross-checks run tests/models/sklearn_oracle.py.
decant_add_test(decant_models_test
  model_file_test.cpp
  random_forest_test.cpp
  gaussian_process_test.cpp
  training_values_test.cpp
)
target_link_libraries(decant_models_test PRIVATE decant_models decant_engine nlohmann_json::nlohmann_json)

# The plugins through their C ABI: the test dlopens the built libraries.
decant_add_test(decant_models_plugins_test plugins_test.cpp)
target_link_libraries(decant_models_plugins_test PRIVATE decant_models decant_plugin_sdk ${CMAKE_DL_LIBS})
add_dependencies(decant_models_plugins_test decant_random_forest decant_gaussian_process)

# `decant ml` through the built command line.
decant_add_test(decant_ml_command_test ml_command_test.cpp)
target_link_libraries(decant_ml_command_test PRIVATE decant_models)
add_dependencies(decant_ml_command_test decant)
