#include "apps/plugin_options.hpp"

#include <iostream>

namespace decant::cli {

plugin::PluginRegistry load_registry(const std::vector<std::string>& extra) {
  plugin::PluginRegistry registry = plugin::PluginRegistry::with_default_plugins(extra);
  for (const plugin::LoadError& e : registry.errors()) std::cerr << "plugin load error: " << e.message() << "\n";
  return registry;
}

}  // namespace decant::cli
