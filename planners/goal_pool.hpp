// Planning: the goals of several progress files run as one pool over the team. Each file
// is resumed from what it holds (the root reads it, every member parses the same text),
// the missing goals are shared over the members, and the root saves every finished goal
// as it arrives, so a run killed at any moment continues from its last saved goal. The
// experiment's stages and the trade-off curve both run their goals this way.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "planners/experiment.hpp"
#include "planners/team.hpp"

namespace decant::planning {

// One progress file's goals 0..count-1, all of one round, phase and planner.
struct GoalSet {
  std::filesystem::path progress;
  int count = 0;
  int round = 1;
  std::string phase, planner;
  std::vector<GoalRecord> records;  // the finished goals, sorted by index
};

// Reads every set's progress file into `records`. Throws std::runtime_error naming the
// file when it holds a goal of another round, phase or planner, a repeated goal, or one
// beyond `count`.
void load_goal_sets(std::vector<GoalSet>& sets, Team& team);

// Runs every set's missing goals over the team; `run(set, k)` plans and executes goal k
// of sets[set] (on any member). On the root, the observer sees one phase named `label`
// over all goals of all sets, and `detail(set)` names the set in its progress line.
// Afterwards every member holds every set's records.
void run_goal_pool(std::vector<GoalSet>& sets, const std::string& label,
                   const std::function<GoalRecord(std::size_t set, int k)>& run, Team& team,
                   const ExperimentObserver& observer, const std::function<std::string(std::size_t set)>& detail);

// "12/50 plans, 9 succeeded".
std::string summary_of(const std::vector<GoalRecord>& records);

}  // namespace decant::planning
