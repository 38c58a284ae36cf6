# Tests of the learned models (random forest, Gaussian process, model files, plugins,
# `decant ml`); the scikit-learn cross-checks run tests/models/sklearn_oracle.py.
decant_add_test(decant_models_test
  model_file_test.cpp
  random_forest_test.cpp
  gaussian_process_test.cpp
)
target_link_libraries(decant_models_test PRIVATE decant_models nlohmann_json::nlohmann_json)
