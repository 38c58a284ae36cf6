// Fuzz target: the scene loader (parse_scene_json + validate_scene). A scene it accepts and
// that is small enough to step quickly is stepped a few times: a valid scene must never
// hand a non-finite value to Embree (an assertion there aborted the engine) or leave a
// particle at a non-finite position.
#include <cmath>

#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  SceneDef scene;
  try {
    scene = parse_scene_json(std::string(fuzz::bytes(data, size)), "fuzz.json");
  } catch (const SceneError&) {
    return 0;
  }
  FUZZ_CHECK(parse_scene_json(scene_to_json(scene), "again.json").solver.max_particles == scene.solver.max_particles);
  // Step only what runs in milliseconds: few particles, a small grid, little work per step.
  const SolverSettings& s = scene.solver;
  const BoundsDef& b = scene.bounds;
  const double cells = (b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z) /
                       std::pow(static_cast<double>(s.smoothing_radius), 3);
  if (particle_budget(scene).total() > 9000 || cells > 2e5 || s.substeps * s.iterations > 32) return 0;
  Simulation sim(scene, 1);
  const float move = 0.7f * sim.model().max_step_translation(), turn = sim.model().max_step_rotation();
  const PoseIncrement increments[] = {{}, {move, move, turn}, {-move, 0, -turn}};
  for (const PoseIncrement& increment : increments) {
    sim.step(increment);
    const State& state = sim.state();
    for (std::size_t i = 0; i < state.size(); ++i)
      FUZZ_CHECK(std::isfinite(state.x[i]) && std::isfinite(state.y[i]) && std::isfinite(state.z[i]));
  }
  return 0;
}
