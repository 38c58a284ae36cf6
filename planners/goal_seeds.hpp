// Planning: where the randomness of every goal of the experiment comes from. Each goal's
// task parameters and its planner's sampler are seeded from the experiment's seed, the
// phase and the goal's index, in separate derivation domains: no collection goal of any
// round is a test goal, and no planner seed is shared between the two.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "planners/task.hpp"

namespace decant::planning {

// SplitMix64 folded over `parts`: a well-mixed 64-bit seed for each distinct list. The
// planners' one seed mixer (the planner seeds each expansion's samples with it too).
std::uint64_t derive_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> parts);

struct GoalSeeds {
  std::string task;           // a registered task's name
  std::uint64_t goal = 0;     // samples the goal (x_d, z_d) or V
  std::uint64_t planner = 0;  // seeds the planner's parameter sampler
};

// Goal k of a collection phase ("collect_f" or "collect_mde") in `round`: of the task
// tasks[k % tasks.size()] (by default D_f is all WaterInBox, the data the Pour model
// learns from, and D_MDE alternates BoxAtLocation and WaterInBox).
GoalSeeds collection_goal(std::uint64_t seed, int round, const std::string& phase, int k,
                          const std::vector<std::string>& tasks);
// Test goal k of `task`: the same in every round and for both planners ("ours", "control").
// The paper's two tasks keep the codes 1 and 2 (so their goals are those of earlier
// releases); any other task's code is a 64-bit FNV-1a hash of its name with the top bit set.
GoalSeeds test_goal(std::uint64_t seed, const std::string& task, int k);

// The goal's task, its goal drawn by the task with the goal seed.
Task sample_goal(const GoalSeeds& g, const TaskSet& tasks);

// Seeds of the fits and the MDE train/validation split of `round`.
enum class FitPurpose : std::uint64_t { EffectModels = 1, MdeSplit = 2, Mdes = 3 };
std::uint64_t fitting_seed(std::uint64_t seed, int round, FitPurpose purpose);

}  // namespace decant::planning
