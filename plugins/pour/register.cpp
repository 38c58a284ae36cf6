// Skill plugin "pour": from a pour region beside and above the target glass, rotates the
// pourer to theta_d and back to 0 (ramp, hold, ramp back, hold; see README.md).
#include <algorithm>
#include <cmath>

#include "decant_skill.hpp"

namespace {

constexpr decant_param_spec kParams[] = {
    {"theta_d", 0.6, 2.0, "pour angle, rad (positive tips the pourer towards the target)"},
};

// Phase durations in seconds; the ramps stay under 3 rad/s for every theta_d.
constexpr double kRampSeconds = 0.8, kHoldSeconds = 0.8, kRampBackSeconds = 0.8, kSettleSeconds = 0.4;
constexpr double kMinWater = 0.05;  // fraction of all water the pourer must hold
constexpr double kMaxTilt = 0.1;    // rad: start upright
// The pour region of the pourer's inner-floor centre, relative to the target: the gap
// from the target's near outer wall back to the pourer's centre, and the height above the rim.
// In scenes/pour_water.json: x in [0.10, 0.15], z in [0.42, 0.52]. Its lowest point keeps
// the tilted pourer clear of the target for every theta_d (the engine would refuse the move).
constexpr double kGapMin = 0.23, kGapMax = 0.28;
constexpr double kHeightMin = 0.26, kHeightMax = 0.36;
constexpr double kSlack = 1e-6;  // m: poses are floats in the engine, so edges are not exact

class Pour {
 public:
  static constexpr decant::sdk::SkillInfo info{
      "pour", "1.0.0", "from the pour region beside and above the target, tilts to theta_d and back to 0",
      kParams, 1000};

  static bool precondition(const decant_scene_info& scene, const decant_state& s, decant::sdk::Params) {
    const double near_wall =
        scene.target_position[0] - scene.target_inner_size[0] / 2 - scene.target_wall_thickness;
    const double rim = scene.target_position[2] + scene.target_inner_size[2];
    const double gap = near_wall - s.x, height = s.z - rim;
    return s.w_cc >= kMinWater && std::abs(s.theta) <= kMaxTilt && gap >= kGapMin - kSlack &&
           gap <= kGapMax + kSlack && height >= kHeightMin - kSlack && height <= kHeightMax + kSlack;
  }

  Pour(const decant_scene_info& scene, const decant_state& s0, decant::sdk::Params p)
      : x0_(s0.x), z0_(s0.z), theta0_(s0.theta), theta_d_(p[0]) {
    const auto steps = [&](double seconds) { return std::max(1, static_cast<int>(std::lround(seconds / scene.time_step))); };
    ramp_end_ = steps(kRampSeconds);
    hold_end_ = ramp_end_ + steps(kHoldSeconds);
    back_end_ = hold_end_ + steps(kRampBackSeconds);
    settle_end_ = back_end_ + steps(kSettleSeconds);
  }

  decant::sdk::Command step(const decant_state& s, uint32_t k) {
    const int n = static_cast<int>(k) + 1;  // the reference angle at the end of this step
    double reference = 0;
    if (n <= ramp_end_)
      reference = theta0_ + (theta_d_ - theta0_) * n / ramp_end_;
    else if (n <= hold_end_)
      reference = theta_d_;
    else if (n <= back_end_)
      reference = theta_d_ * (1.0 - static_cast<double>(n - hold_end_) / (back_end_ - hold_end_));
    return {x0_ - s.x, z0_ - s.z, reference - s.theta, n >= settle_end_};
  }

 private:
  double x0_, z0_, theta0_, theta_d_;
  int ramp_end_ = 0, hold_end_ = 0, back_end_ = 0, settle_end_ = 0;
};

}  // namespace

DECANT_PLUGIN(registrar) { registrar.add(decant::sdk::make_skill<Pour>()); }
