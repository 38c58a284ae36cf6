# Off-screen renderer (placeholder until the renderer lands).
add_library(decant_render INTERFACE)
