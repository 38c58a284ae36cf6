// Plugin host: what the engine's side hands across the ABI: the read-only scene facts a
// skill sees (decant_scene_info) and the high-level state in its C form.
#pragma once

#include "engine/measure.hpp"
#include "engine/model.hpp"
#include "engine/plugin/decant_plugin.h"

namespace decant::plugin {

// Throws std::invalid_argument naming the scene when it has no controllable container
// or no target for it.
decant_scene_info make_scene_info(const Model& model);

decant_state to_c_state(const HighLevelState& s);
HighLevelState from_c_state(const decant_state& s);

}  // namespace decant::plugin
