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
