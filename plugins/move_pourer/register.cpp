// Skill plugin "move_pourer": carries the upright pourer to (x_d, z_d) along a straight
// line of 7 waypoints with a proportional controller (see README.md for the numbers).
#include <algorithm>
#include <cmath>

#include "decant_skill.hpp"

namespace {

constexpr decant_param_spec kParams[] = {
    {"x_d", -0.30, 0.20, "goal x of the pourer's inner-floor centre, m"},
    {"z_d", 0.03, 0.63, "goal z of the pourer's inner-floor centre, m"},
};

constexpr int kWaypoints = 7;
constexpr double kGain = 0.2;               // fraction of the error to the waypoint closed per step
constexpr double kGoalTolerance = 0.005;    // m: done this close to (x_d, z_d)
constexpr double kMaxTilt = 0.1;            // rad: only an upright pourer is carried
constexpr double kClearance = 0.005;        // m: path margin around the target glass

// Whether the segment a-b misses the rectangle [x0, x1] x [z0, z1] (Liang-Barsky clipping).
bool segment_misses_box(double ax, double az, double bx, double bz, double x0, double x1, double z0, double z1) {
  double t_in = 0, t_out = 1;
  const double d[2] = {bx - ax, bz - az};
  const double p[2] = {ax, az}, lo[2] = {x0, z0}, hi[2] = {x1, z1};
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0) {
      if (p[axis] <= lo[axis] || p[axis] >= hi[axis]) return true;
      continue;
    }
    double t0 = (lo[axis] - p[axis]) / d[axis], t1 = (hi[axis] - p[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
    if (t_in >= t_out) return true;
  }
  return false;
}

class MovePourer {
 public:
  static constexpr decant::sdk::SkillInfo info{
      "move_pourer", "1.0.0",
      "moves the upright pourer to (x_d, z_d) along a straight line of 7 waypoints (P control)", kParams, 400};

  // Holds when the pourer is upright and the straight path keeps its outer box (with a
  // margin) off the target's outer box and above the floor.
  static bool precondition(const decant_scene_info& scene, const decant_state& s, decant::sdk::Params p) {
    if (std::abs(s.theta) > kMaxTilt) return false;
    const double pourer_half = scene.pourer_inner_size[0] / 2 + scene.pourer_wall_thickness;
    const double target_half = scene.target_inner_size[0] / 2 + scene.target_wall_thickness;
    if (p[1] - scene.pourer_wall_thickness < scene.bounds_min[2] + kClearance) return false;
    // The region the pourer's floor centre must avoid: the target grown by the pourer's extent.
    const double x0 = scene.target_position[0] - target_half - pourer_half - kClearance;
    const double x1 = scene.target_position[0] + target_half + pourer_half + kClearance;
    const double z0 = scene.target_position[2] - scene.target_wall_thickness - scene.pourer_inner_size[2] - kClearance;
    const double z1 = scene.target_position[2] + scene.target_inner_size[2] + scene.pourer_wall_thickness + kClearance;
    return segment_misses_box(s.x, s.z, p[0], p[1], x0, x1, z0, z1);
  }

  MovePourer(const decant_scene_info&, const decant_state& s0, decant::sdk::Params p)
      : start_x_(s0.x), start_z_(s0.z), goal_x_(p[0]), goal_z_(p[1]) {
    const double length = std::hypot(goal_x_ - start_x_, goal_z_ - start_z_);
    advance_distance_ = 0.5 * length / kWaypoints;
  }

  decant::sdk::Command step(const decant_state& s, uint32_t) {
    double wx = 0, wz = 0;
    waypoint(wx, wz);
    // Move on once halfway to the waypoint, so the pourer does not stop at each one.
    while (waypoint_ < kWaypoints && std::hypot(wx - s.x, wz - s.z) < advance_distance_) {
      ++waypoint_;
      waypoint(wx, wz);
    }
    // On a straight line the goal is only this close at the end.
    const bool done = std::hypot(goal_x_ - s.x, goal_z_ - s.z) < kGoalTolerance;
    return {kGain * (wx - s.x), kGain * (wz - s.z), 0.0, done};
  }

 private:
  void waypoint(double& x, double& z) const {
    const double t = static_cast<double>(waypoint_) / kWaypoints;
    x = start_x_ + t * (goal_x_ - start_x_);
    z = start_z_ + t * (goal_z_ - start_z_);
  }

  double start_x_, start_z_, goal_x_, goal_z_;
  double advance_distance_ = 0;
  int waypoint_ = 1;  // 1..kWaypoints; the last one is the goal
};

}  // namespace

DECANT_PLUGIN(registrar) { registrar.add(decant::sdk::make_skill<MovePourer>()); }
