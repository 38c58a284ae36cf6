add_library(decant_engine
  actions.cpp
  container.cpp
  csv.cpp
  embree_mesh.cpp
  frames.cpp
  input_limits.cpp
  output_lock.cpp
  measure.cpp
  model.cpp
  scene.cpp
  simulation.cpp
  snapshot.cpp
  solver.cpp
)
target_link_libraries(decant_engine
  PUBLIC decant_options nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
  PRIVATE embree)


add_subdirectory(plugin)

# The neighbour loops vectorise through `#pragma omp simd` reductions (no OpenMP runtime).
# -ffast-math, for this file only, lets max() if-convert (no FP traps) and turns sqrt and
# division into reciprocal-square-root estimates with a Newton step: 25% faster steps
# (fluid_benchmarks). Results stay bitwise reproducible for a given binary and any thread
# count; no NaN or infinity is ever computed here (the sentinels are far, not infinite).
set_source_files_properties(solver.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-ffast-math")
