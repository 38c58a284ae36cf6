// Command line: a scene as every command loads it (validated by the engine, and its camera
// by the renderer, so that `simulate` refuses what `render` would), and the step count of
// a run driven by an actions CSV.
#pragma once

#include <cstdint>
#include <string>

#include "engine/actions.hpp"
#include "engine/scene.hpp"

namespace decant::cli {

// Throws SceneError naming the file and the field (the camera too).
SceneDef load_scene(const std::string& path);

// --steps, or without it the default extended to the last action row, for a run that
// starts after `first_step` (a snapshot's step). Rows after an explicit --steps are not
// run; a note on stderr says so.
int steps_with_actions(int steps, bool steps_given, const ActionSchedule& actions, std::int64_t first_step = 0);

}  // namespace decant::cli
