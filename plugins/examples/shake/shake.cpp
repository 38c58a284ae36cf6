// A skill plugin built outside the Decant tree: tilts the pourer to theta_d and stops.
#include <cmath>

#include "decant_skill.hpp"

namespace {
constexpr decant_param_spec kParams[] = {{"theta_d", -0.5, 0.5, "tilt angle, rad"}};

class Tilt {  // the controller: one object per execution
 public:
  static constexpr decant::sdk::SkillInfo info{"tilt", "0.1.0", "tilts the pourer to theta_d", kParams, 200};

  static bool precondition(const decant_scene_info&, const decant_state& s, decant::sdk::Params) {
    return std::abs(s.theta) < 0.1;  // optional; start upright
  }

  Tilt(const decant_scene_info&, const decant_state&, decant::sdk::Params p) : theta_d_(p[0]) {}

  decant::sdk::Command step(const decant_state& s, uint32_t) {  // every control step
    const double error = theta_d_ - s.theta;
    return {0.0, 0.0, 0.3 * error, std::abs(error) < 0.005};  // dx, dz, dtheta, done
  }

 private:
  double theta_d_;
};
}  // namespace

DECANT_PLUGIN(registrar) { registrar.add(decant::sdk::make_skill<Tilt>()); }
