// Plugin tests: shared helpers: where the build put the plugins, the built-in registry,
// and variants of scenes/pour_water.json with the pourer (and its water) moved elsewhere.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "engine/plugin/registry.hpp"
#include "engine/scene.hpp"

namespace decant::plugin::test {

inline std::string build_dir() {
  const char* dir = std::getenv("DECANT_BUILD_DIR");
  if (!dir) ADD_FAILURE() << "DECANT_BUILD_DIR is not set (run the tests through ctest)";
  return dir ? dir : ".";
}

inline std::string broken_plugin(const std::string& name) {
  return build_dir() + "/tests/plugins/broken/" + name + ".so";
}

// Only the plugins built with this tree (not DECANT_PLUGIN_PATH of whoever runs the tests).
inline PluginRegistry builtin_registry() {
  PluginRegistry registry;
  for (const std::string& folder : builtin_plugin_folders()) registry.load(folder);
  return registry;
}

// scenes/pour_water.json with the pourer's inner-floor centre at (x, z), its water moved along.
inline SceneDef pour_water_with_pourer_at(double x, double z) {
  SceneDef scene = load_scene_file("scenes/pour_water.json");
  ContainerDef& pourer = scene.containers[scene.controllable_index()];
  const float dx = static_cast<float>(x) - pourer.position.x, dz = static_cast<float>(z) - pourer.position.z;
  pourer.position.x += dx;
  pourer.position.z += dz;
  for (FluidBlockDef& block : scene.fluid_blocks) {
    block.min.x += dx;
    block.max.x += dx;
    block.min.z += dz;
    block.max.z += dz;
  }
  return scene;
}

}  // namespace decant::plugin::test
