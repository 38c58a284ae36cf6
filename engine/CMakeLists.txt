add_library(decant_engine
  actions.cpp
  boundary_samples.cpp
  cell_grid.cpp
  container.cpp
  container_collision.cpp
  csv.cpp
  embree_mesh.cpp
  frames.cpp
  input_limits.cpp
  json_fields.cpp
  output_lock.cpp
  measure.cpp
  model.cpp
  neighbour_search.cpp
  pbf_kernels.cpp
  scene.cpp
  scene_builders.cpp
  setting.cpp
  simd_path.cpp
  simulation.cpp
  snapshot.cpp
  solver.cpp
  validation.cpp
)
target_link_libraries(decant_engine
  PUBLIC decant_options nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
  PRIVATE embree)


add_subdirectory(plugin)

# The neighbour loops vectorise through `#pragma omp simd` (no OpenMP runtime). The PBF
# kernels, and only they, are compiled with -ffast-math: it lets max() if-convert (no FP
# traps) and turns sqrt and division into reciprocal-square-root estimates with a Newton
# step (fluid_benchmarks: 25% faster steps). No NaN or infinity is ever computed there (the
# sentinels are far, not infinite). Embree's collision geometry keeps IEEE arithmetic.
set_source_files_properties(pbf_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-ffast-math")
set_source_files_properties(container_collision.cpp PROPERTIES COMPILE_OPTIONS "-fopenmp-simd")
# Both SIMD paths of the neighbour search must find the same neighbours: no FMA.
set_source_files_properties(neighbour_search.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
