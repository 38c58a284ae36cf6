#include "engine/measure.hpp"

namespace decant {

Measurement measure(const Model& model, const State& state) {
  Measurement m;
  m.time = state.time;
  m.step = state.step;
  const auto& containers = model.containers();
  std::vector<std::int64_t> counts(containers.size(), 0);
  std::int64_t inside_any = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    const Vec3 p = state.position(i);
    for (std::size_t c = 0; c < containers.size(); ++c)
      if (containers[c].inside_inner_volume(state.container_poses[c].to_local(p))) {
        ++counts[c];
        ++inside_any;
        break;  // inner volumes never overlap
      }
  }
  const double n = static_cast<double>(std::max<std::size_t>(state.size(), 1));
  for (std::int64_t c : counts) m.fraction_in.push_back(static_cast<double>(c) / n);
  m.spilled = state.size() == 0 ? 0.0 : static_cast<double>(static_cast<std::int64_t>(state.size()) - inside_any) / n;
  if (model.controllable_index() >= 0) m.controllable_pose = state.container_poses[model.controllable_index()];
  return m;
}

HighLevelState high_level_state(const Model& model, const Measurement& m) {
  HighLevelState s;
  s.x = m.controllable_pose.x;
  s.z = m.controllable_pose.z;
  s.theta = m.controllable_pose.theta;
  if (model.controllable_index() >= 0) s.w_cc = m.fraction_in[model.controllable_index()];
  if (model.target_index() >= 0) s.w_tc = m.fraction_in[model.target_index()];
  return s;
}

}  // namespace decant
