// Planning: the Figure-4-style bar chart of an experiment (plan-found rate and execution
// success given a plan, with and without model preconditions), as a PNG.
#pragma once

#include <string>
#include <vector>

#include "planners/experiment.hpp"

namespace decant::planning {

// Draws the rows of one round (two panels, a bar per task and planner) and writes the
// PNG atomically. Throws std::runtime_error when the file cannot be written.
void write_figure4(const std::vector<SummaryRow>& rows, int round, const std::string& path);

}  // namespace decant::planning
