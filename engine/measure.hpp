// Engine: what the planner sees of a State: the fraction of the water inside each
// container (tested in the container's own frame), what spilled, the controllable pose.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/model.hpp"

namespace decant {

struct Measurement {
  double time = 0;
  std::int64_t step = 0;
  std::vector<double> fraction_in;  // per container, in scene order
  double spilled = 0;               // fraction inside no container
  Pose controllable_pose;           // zero pose when no container is controllable
};

Measurement measure(const Model& model, const State& state);

// The paper's high-level state s = [x, z, theta, w_cc, w_tc]: the controllable container's
// pose and the fractions of water in it and in the target.
struct HighLevelState {
  double x = 0, z = 0, theta = 0, w_cc = 0, w_tc = 0;
  std::array<double, 5> as_array() const { return {x, z, theta, w_cc, w_tc}; }
};
HighLevelState high_level_state(const Model& model, const Measurement& m);

}  // namespace decant
