// Broken plugin for the handshake tests: registers a skill whose struct_size is smaller
// than the first release of decant_skill (a field of ABI 1 is missing).
#include <cstddef>

#include "decant_skill.hpp"

namespace {
struct Small {
  static constexpr decant::sdk::SkillInfo info{"small_struct", "1.0.0", "", {}, 10};
  Small(const decant_scene_info&, const decant_state&, decant::sdk::Params) {}
  decant::sdk::Command step(const decant_state&, uint32_t) { return {}; }
};
}  // namespace

DECANT_PLUGIN(registrar) {
  decant_skill skill = decant::sdk::make_skill<Small>();
  skill.struct_size = offsetof(decant_skill, controller_destroy);
  registrar.add(skill);
}
