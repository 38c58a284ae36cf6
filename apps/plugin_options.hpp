// Command line: the plugin registry as every command that uses skills or models loads it,
// with the wording of its --plugin option and of the search order.
#pragma once

#include <string>
#include <vector>

#include "engine/plugin/registry.hpp"

namespace decant::cli {

inline constexpr const char* kPluginOptionHelp = "also load this plugin library (or every *.so in this folder)";
inline constexpr const char* kPluginSearchEpilog =
    "Plugins are loaded from the folder next to the decant binary (plugins/, or\n"
    "lib/decant/plugins/ when installed), then from each folder of DECANT_PLUGIN_PATH\n"
    "(colon-separated), then from every --plugin PATH.\n";

// The built-in plugins, DECANT_PLUGIN_PATH and `extra`; each library that fails to load is
// reported on stderr (the others are still usable).
plugin::PluginRegistry load_registry(const std::vector<std::string>& extra);

}  // namespace decant::cli
