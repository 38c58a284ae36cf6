# Planning module (placeholder until the planner lands).
add_library(decant_planners INTERFACE)
