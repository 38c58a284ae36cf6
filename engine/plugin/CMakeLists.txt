# The plugin SDK: the C ABI header and its C++ helpers (header-only, installed).
add_library(decant_plugin_sdk INTERFACE)
target_include_directories(decant_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/decant>)
