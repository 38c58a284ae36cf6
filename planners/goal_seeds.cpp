#include "planners/goal_seeds.hpp"

#include <stdexcept>

#include "common/fnv1a.hpp"
#include "engine/plugin/decant_random.hpp"

namespace decant::planning {

namespace {
// The first part of every derivation: collection, test and fitting seeds never share a list.
enum Domain : std::uint64_t { kCollection = 1, kTest = 2, kFitting = 3 };
enum Role : std::uint64_t { kGoal = 0, kPlanner = 1 };
}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> parts) {
  std::uint64_t z = seed;
  for (std::uint64_t p : parts) z = sdk::splitmix64_mix(z + sdk::kSplitMix64Increment * (p + 1));
  return z;
}

GoalSeeds collection_goal(std::uint64_t seed, int round, const std::string& phase, int k,
                          const std::vector<std::string>& tasks) {
  std::uint64_t code = 0;
  if (phase == "collect_f")
    code = 1;
  else if (phase == "collect_mde")
    code = 2;
  else
    throw std::invalid_argument("collection_goal: unknown phase '" + phase + "'");
  const auto r = static_cast<std::uint64_t>(round), index = static_cast<std::uint64_t>(k);
  GoalSeeds g;
  if (tasks.empty()) throw std::invalid_argument("collection_goal: no task for phase '" + phase + "'");
  g.task = tasks[static_cast<std::size_t>(k) % tasks.size()];
  g.goal = derive_seed(seed, {kCollection, r, code, index, kGoal});
  g.planner = derive_seed(seed, {kCollection, r, code, index, kPlanner});
  return g;
}

namespace {
std::uint64_t task_code(const std::string& task) {
  if (task == "box-at-location") return 1;
  if (task == "water-in-box") return 2;
  return fnv1a64(task) | (1ull << 63);
}
}  // namespace

GoalSeeds test_goal(std::uint64_t seed, const std::string& task, int k) {
  const std::uint64_t code = task_code(task), index = static_cast<std::uint64_t>(k);
  return {task, derive_seed(seed, {kTest, code, index, kGoal}), derive_seed(seed, {kTest, code, index, kPlanner})};
}

Task sample_goal(const GoalSeeds& g, const TaskSet& tasks) { return tasks.sampled(g.task, g.goal); }

std::uint64_t fitting_seed(std::uint64_t seed, int round, FitPurpose purpose) {
  return derive_seed(seed, {kFitting, static_cast<std::uint64_t>(round), static_cast<std::uint64_t>(purpose)});
}

}  // namespace decant::planning
