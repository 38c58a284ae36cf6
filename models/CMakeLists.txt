# Effect models and model-deviation estimators: the random forest and the Gaussian
# process as a plain C++ library, and each as an effect-model plugin.
add_library(decant_models STATIC
  model_file.cpp
  training_values.cpp
  standardizer.cpp
  random_forest.cpp
  matern_kernel.cpp
  dense_cholesky.cpp
  bounded_minimizer.cpp
  gaussian_process.cpp
  column_model.cpp
)
# L-BFGS-B 3.0 (Debian's liblbfgsb-dev), the Fortran code scipy's optimiser runs.
find_library(DECANT_LBFGSB_LIBRARY NAMES lbfgsb REQUIRED)
target_link_libraries(decant_models PUBLIC decant_options Eigen3::Eigen TBB::tbb ${DECANT_LBFGSB_LIBRARY})
# Linked into the plugins below: position-independent, and nothing of it exported from them.
set_target_properties(decant_models PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The learned models as effect-model plugins: random_forest and gaussian_process_mde (README.md).
foreach(plugin random_forest gaussian_process)
  decant_add_plugin(decant_${plugin} plugins/${plugin}_plugin.cpp plugins/plugin_support.cpp)
  target_link_libraries(decant_${plugin} PRIVATE decant_models nlohmann_json::nlohmann_json)
endforeach()

# The analytic models (kinematic/) are a plugin of their own, added when the folder exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kinematic/CMakeLists.txt)
  add_subdirectory(kinematic)
endif()
