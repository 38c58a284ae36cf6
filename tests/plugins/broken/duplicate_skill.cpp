// Broken plugin for the handshake tests: built twice (two libraries) that both register
// the skill "duplicate"; the second library to load must be refused.
#include "decant_skill.hpp"

namespace {
struct Duplicate {
  static constexpr decant::sdk::SkillInfo info{"duplicate", "1.0.0", "", {}, 10};
  Duplicate(const decant_scene_info&, const decant_state&, decant::sdk::Params) {}
  decant::sdk::Command step(const decant_state&, uint32_t) { return {0, 0, 0, true}; }
};
}  // namespace

DECANT_PLUGIN(registrar) { registrar.add(decant::sdk::make_skill<Duplicate>()); }
