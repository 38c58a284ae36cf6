// Engine: a schedule of pose increments for the controllable container, read from a CSV
// with header step,dx,dz,dtheta (step k moves the state from step k-1 to step k).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "engine/model.hpp"

namespace decant {

struct ActionSchedule {
  std::map<std::int64_t, PoseIncrement> by_step;
  // The increment applied during step k (1-based); zero where no row was given.
  PoseIncrement at(std::int64_t step) const {
    auto it = by_step.find(step);
    return it == by_step.end() ? PoseIncrement{} : it->second;
  }
  std::int64_t last_step() const { return by_step.empty() ? 0 : by_step.rbegin()->first; }
};

// Throws CsvError naming the file, row and column: wrong header, non-numbers, a step that
// is not a whole number in 1..limits::kSteps or repeats, or an increment over the speed limits.
ActionSchedule load_actions_csv(const std::string& path, const Model& model);
ActionSchedule parse_actions_csv(std::string_view text, const std::string& source, const Model& model);

}  // namespace decant
