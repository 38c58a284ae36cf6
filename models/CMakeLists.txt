# Effect models and model-deviation estimators: the random forest and the Gaussian
# process as a plain C++ library, and each as an effect-model plugin.
add_library(decant_models STATIC
  model_file.cpp
  standardizer.cpp
  random_forest.cpp
  matern_kernel.cpp
  dense_cholesky.cpp
  bounded_minimizer.cpp
  gaussian_process.cpp
)
target_link_libraries(decant_models PUBLIC decant_options Eigen3::Eigen TBB::tbb)
set_target_properties(decant_models PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The kinematic MovePourer model lives in its own folder, added when it exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kinematic/CMakeLists.txt)
  add_subdirectory(kinematic)
endif()
