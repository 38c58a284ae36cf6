add_library(decant_engine
  actions.cpp
  atomic_file.cpp
  container.cpp
  csv.cpp
  embree_mesh.cpp
  frames.cpp
  measure.cpp
  model.cpp
  scene.cpp
  simulation.cpp
  solver.cpp
)
target_link_libraries(decant_engine
  PUBLIC decant_options nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
  PRIVATE embree)


add_subdirectory(plugin)

# The neighbour loops rely on `#pragma omp simd` reductions (no OpenMP runtime) and on
# sqrt without errno or FP traps (so that max() if-converts), so that they vectorise.
set_source_files_properties(solver.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno;-fno-trapping-math")
