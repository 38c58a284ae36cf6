// Fuzz target: the experiment configuration (parse_experiment_config). What it accepts
// must serialise and parse back to the same configuration.
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "planners/experiment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant::planning;
  ExperimentConfig config;
  try {
    config = parse_experiment_config(std::string(decant::fuzz::bytes(data, size)), "fuzz.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::string text = experiment_config_to_json(config);
  FUZZ_CHECK(experiment_config_to_json(parse_experiment_config(text, "again.json")) == text);
  return 0;
}
