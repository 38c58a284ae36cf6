// Tests: the registry of the plugins this build made (build/bin/plugins), loaded once per
// test binary and shared by its tests.
#pragma once

#include "engine/plugin/registry.hpp"
#include "tests/engine/test_support.hpp"

namespace decant::testing {

inline const plugin::PluginRegistry& built_plugins() {
  static const plugin::PluginRegistry registry = [] {
    plugin::PluginRegistry r;
    r.load(build_dir() + "/bin/plugins");
    return r;
  }();
  return registry;
}

}  // namespace decant::testing
