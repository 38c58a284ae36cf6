// Fuzz target: the actions CSV (parse_actions_csv) against the shipped scene's limits.
#include <cmath>

#include "engine/actions.hpp"
#include "engine/csv.hpp"
#include "engine/input_limits.hpp"
#include "engine/model.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  static const Model model(load_scene_file(fuzz::source_file("scenes/pour_water.json")));
  ActionSchedule schedule;
  try {
    schedule = parse_actions_csv(fuzz::bytes(data, size), "fuzz.csv", model);
  } catch (const CsvError&) {
    return 0;
  }
  for (const auto& [step, increment] : schedule.by_step) {
    FUZZ_CHECK(step >= 1 && step <= limits::kSteps);
    FUZZ_CHECK(std::hypot(increment.dx, increment.dz) <= model.max_step_translation() * (1 + 1e-5));
    FUZZ_CHECK(std::abs(increment.dtheta) <= model.max_step_rotation() * (1 + 1e-5));
  }
  return 0;
}
