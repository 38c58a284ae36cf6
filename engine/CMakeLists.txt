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
  provenance.cpp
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


# What `decant --version` and provenance.json say about the build (engine/provenance.hpp):
# the git commit is read at every build, the compiler and flags at configure time.
set(decant_generated "${CMAKE_BINARY_DIR}/generated")
add_custom_target(decant_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${decant_generated}/decant_git_commit.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
  BYPRODUCTS ${decant_generated}/decant_git_commit.h
  COMMENT "Reading the git commit")
add_dependencies(decant_engine decant_git_commit)
string(TOUPPER "${CMAKE_BUILD_TYPE}" decant_build_type)
set(decant_build_flags "${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${decant_build_type}}")
if(DECANT_SANITIZE)
  string(APPEND decant_build_flags " -fsanitize=address,undefined")
elseif(DECANT_TSAN)
  string(APPEND decant_build_flags " -fsanitize=thread")
elseif(DECANT_FUZZ)
  string(APPEND decant_build_flags " -fsanitize=fuzzer-no-link,address,undefined")
endif()
string(REGEX REPLACE "  +" " " decant_build_flags "${decant_build_flags}")
string(STRIP "${decant_build_flags}" decant_build_flags)
set_source_files_properties(provenance.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${decant_generated}"
  COMPILE_DEFINITIONS "DECANT_VERSION=\"${PROJECT_VERSION}\";DECANT_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";DECANT_BUILD_FLAGS=\"${decant_build_flags}\"")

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
