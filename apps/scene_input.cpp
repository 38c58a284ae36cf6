#include "apps/scene_input.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "render/camera.hpp"

namespace decant::cli {

SceneDef load_scene(const std::string& path) {
  SceneDef scene = load_scene_file(path);
  if (!scene.camera.empty()) {
    try {
      render::camera_from_spec(scene.camera, Box{{-1, -1, 0}, {1, 1, 1}}, 1.0f);
    } catch (const std::invalid_argument& e) {
      throw SceneError(path, "camera", e.what());
    }
  }
  return scene;
}

int steps_with_actions(int steps, bool steps_given, const ActionSchedule& actions) {
  // last_step() is at most limits::kSteps (load_actions_csv), so it fits an int.
  const int last = static_cast<int>(actions.last_step());
  if (!steps_given) return std::max(steps, last);
  if (last > steps)
    std::fprintf(stderr, "note: the actions after step %d are not applied (--steps %d; the last row is step %d)\n",
                 steps, steps, last);
  return steps;
}

}  // namespace decant::cli
