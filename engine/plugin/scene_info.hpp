// Plugin host: what the engine's side hands across the ABI: the read-only scene facts a
// skill sees (decant_scene_info) and the high-level state in its C form.
#pragma once

#include "engine/measure.hpp"
#include "engine/model.hpp"
#include "engine/plugin/decant_plugin.h"

#include <vector>

namespace decant::plugin {

// Throws std::invalid_argument naming the scene when it has no controllable container
// or no target for it.
decant_scene_info make_scene_info(const Model& model);

decant_state to_c_state(const HighLevelState& s);

// The storage behind one decant_observation: refilled from the engine at each step; the
// particle pointers point into `state`, which must outlive the observation's use.
class ObservationBuffer {
 public:
  explicit ObservationBuffer(const Model& model);
  const decant_observation& update(const State& state, const Measurement& m, const HighLevelState& s);

 private:
  const Model& model_;
  std::vector<decant_container_observation> containers_;
  decant_observation observation_{};
};
HighLevelState from_c_state(const decant_state& s);

}  // namespace decant::plugin
