# Effect models and MDEs (placeholder until the learned-models work lands).
add_library(decant_models INTERFACE)
