// make_skill rejects constant parameter bounds that are not lower <= upper at compile
// time. Compiled twice by the tests: with DECANT_BAD_BOUNDS it must fail with the SDK's
// message, without it it must compile.
#include "decant_skill.hpp"

namespace {
#ifdef DECANT_BAD_BOUNDS
constexpr decant_param_spec kParams[] = {{"angle", 1.0, -1.0, "rad"}};
#else
constexpr decant_param_spec kParams[] = {{"angle", -1.0, 1.0, "rad"}};
#endif

struct Tilt {
  static constexpr decant::sdk::SkillInfo info{"tilt", "1.0.0", "", kParams, 10};
  Tilt(const decant_scene_info&, const decant_state&, decant::sdk::Params) {}
  decant::sdk::Command step(const decant_state&, uint32_t) { return {}; }
};
}  // namespace

decant_skill tilt_skill() { return decant::sdk::make_skill<Tilt>(); }
