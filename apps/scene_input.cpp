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

int steps_with_actions(int steps, bool steps_given, const ActionSchedule& actions, std::int64_t first_step) {
  // last_step() is at most limits::kSteps (load_actions_csv) and first_step is not
  // negative (decode_snapshot), so the rows still ahead fit an int.
  const int ahead = static_cast<int>(std::max<std::int64_t>(0, actions.last_step() - first_step));
  if (!steps_given) return std::max(steps, ahead);
  if (ahead > steps)
    std::fprintf(stderr, "note: the actions after step %lld are not applied (--steps %d; the last row is step %lld)\n",
                 static_cast<long long>(first_step + steps), steps, static_cast<long long>(actions.last_step()));
  return steps;
}

}  // namespace decant::cli
