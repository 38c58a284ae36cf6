# The planning module: tasks, the model-precondition planner, plan execution and the
# paper's experiment. Uses the engine and the plugin registry, never a model's internals.
find_package(PNG REQUIRED)
add_library(decant_planners STATIC
  diagnostics.cpp
  execution.cpp
  experiment.cpp
  figure.cpp
  model_set.cpp
  planner.cpp
  plot.cpp
  records.cpp
  task.cpp
)
target_link_libraries(decant_planners PUBLIC decant_engine decant_plugin_host PRIVATE PNG::PNG)
