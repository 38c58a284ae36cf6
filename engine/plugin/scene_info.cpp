#include "engine/plugin/scene_info.hpp"

#include <stdexcept>

namespace decant::plugin {

decant_scene_info make_scene_info(const Model& model) {
  const SceneDef& scene = model.scene();
  if (model.controllable_index() < 0 || model.target_index() < 0)
    throw std::invalid_argument(scene.source + ": skills need a controllable container and a target container");
  const ContainerDef& pourer = scene.containers[model.controllable_index()];
  const ContainerDef& target = scene.containers[model.target_index()];
  decant_scene_info info{};
  info.struct_size = sizeof(decant_scene_info);
  info.time_step = scene.solver.time_step;
  info.max_step_translation = model.max_step_translation();
  info.max_step_rotation = model.max_step_rotation();
  info.start_pose[0] = pourer.position.x;
  info.start_pose[1] = pourer.position.z;
  info.start_pose[2] = pourer.angle;
  const auto copy = [](const Vec3& v, double out[3]) {
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
  };
  copy(pourer.inner_size, info.pourer_inner_size);
  info.pourer_wall_thickness = pourer.wall_thickness;
  copy(target.position, info.target_position);
  copy(target.inner_size, info.target_inner_size);
  info.target_wall_thickness = target.wall_thickness;
  copy(scene.bounds.min, info.bounds_min);
  copy(scene.bounds.max, info.bounds_max);
  return info;
}

decant_state to_c_state(const HighLevelState& s) { return {s.x, s.z, s.theta, s.w_cc, s.w_tc}; }

HighLevelState from_c_state(const decant_state& s) { return {s.x, s.z, s.theta, s.w_cc, s.w_tc}; }

}  // namespace decant::plugin
