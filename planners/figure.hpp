// Planning: the paper's Figure 4 (plan-found rate and execution success given a plan,
// with and without model preconditions) as a PNG, drawn on the plotting canvas.
#pragma once

#include <string>
#include <vector>

#include "planners/experiment.hpp"
#include "planners/plot.hpp"

namespace decant::planning {

// One bar of each panel: a task and planner's two rates (shares in [0, 1]) with the ends
// of their 95% intervals (NaN: no error bar).
struct Figure4Bar {
  std::string task{}, planner{};  // "box-at-location" / "water-in-box"; "ours" / "control"
  double plan_found = 0, plan_found_low = plot::kAuto, plan_found_high = plot::kAuto;
  double success_given_plan = 0, success_low = plot::kAuto, success_high = plot::kAuto;
};

// Two panels (plan found, success given a plan), a bar per task and planner.
plot::Figure figure4(const std::vector<Figure4Bar>& bars, const std::string& title, const std::string& subtitle);
// The same, written atomically. Throws std::runtime_error when the file cannot be written.
void write_figure4(const std::vector<Figure4Bar>& bars, const std::string& title, const std::string& subtitle,
                   const std::string& path);
// Figure 4 of several variants side by side: a column per variant (its title above),
// plan found in the upper row and success given a plan in the lower, on the same axes.
struct Figure4Variant {
  std::string name{};
  std::vector<Figure4Bar> bars{};
};
plot::Figure variants_figure4(const std::vector<Figure4Variant>& variants, const std::string& title,
                              const std::string& subtitle);
// The rows of one round of an experiment.
void write_figure4(const std::vector<SummaryRow>& rows, int round, const std::string& path);

}  // namespace decant::planning
