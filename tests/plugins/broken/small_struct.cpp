// Broken plugin for the handshake tests: registers a skill whose struct_size is smaller
// than the host's decant_skill (as if built against an older header).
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
  skill.struct_size = sizeof(decant_skill) - sizeof(void*);
  registrar.add(skill);
}
