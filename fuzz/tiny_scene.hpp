// Fuzzing: a scene small enough to step in milliseconds (two 6 cm glasses, ~60 particles),
// the seed of fuzz_scene and the scene fuzz_snapshot decodes snapshots for.
#pragma once

#include "engine/scene.hpp"

namespace decant::fuzz {

inline SceneDef tiny_scene() {
  SceneDef tiny;
  tiny.source = "tiny.json";
  tiny.solver.particle_spacing = 0.01f;
  tiny.solver.smoothing_radius = 0.018f;
  tiny.solver.collision_distance = 0.002f;
  tiny.solver.threads = 1;
  tiny.bounds = {{-0.1f, -0.06f, 0.0f}, {0.2f, 0.06f, 0.15f}};
  tiny.containers = {{"pourer", {0.06f, 0.06f, 0.06f}, 0.01f, {0.0f, 0.0f, 0.01f}, 0.0f, true},
                     {"target", {0.06f, 0.06f, 0.04f}, 0.01f, {0.12f, 0.0f, 0.01f}, 0.0f, false}};
  tiny.fluid_blocks = {{{-0.02f, -0.02f, 0.012f}, {0.02f, 0.02f, 0.052f}}};
  return tiny;
}

}  // namespace decant::fuzz
