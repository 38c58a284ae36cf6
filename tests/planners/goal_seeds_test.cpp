// No leakage: over rounds 1-10 of the paper's protocol (N_f = 20, N_MDE = 100, 50 test
// goals per task), no collection goal of any phase is a test goal — neither its goal
// values nor its planner seed — and every seed of the protocol is distinct.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "planners/experiment.hpp"
#include "planners/goal_seeds.hpp"

namespace decant::planning {
namespace {

std::vector<double> goal_values(const GoalSeeds& g, const ExperimentConfig& c) {
  const auto task =
      sample_goal(g, c.regions, c.pour_point, g.task == TaskKind::BoxAtLocation ? c.box_limits : c.water_limits);
  std::vector<double> v{static_cast<double>(g.task)};
  for (int k = 0; k < task->goal_size(); ++k) v.push_back(task->goal_value(k));
  return v;
}

TEST(GoalSeeds, NoCollectionGoalOfRoundsOneToTenIsATestGoal) {
  const ExperimentConfig c = default_experiment_config();
  for (std::uint64_t seed : {0ull, 1ull, 2ull, 123456789ull}) {
    std::set<std::vector<double>> test_values;
    std::set<std::uint64_t> test_planner_seeds, all_seeds;
    std::size_t seeds_drawn = 0;
    for (TaskKind task : {TaskKind::BoxAtLocation, TaskKind::WaterInBox})
      for (int k = 0; k < c.test_goals; ++k) {
        const GoalSeeds g = test_goal(seed, task, k);
        EXPECT_EQ(g.task, task);
        test_values.insert(goal_values(g, c));
        test_planner_seeds.insert(g.planner);
        all_seeds.insert({g.goal, g.planner});
        seeds_drawn += 2;
      }
    ASSERT_EQ(test_values.size(), 2u * c.test_goals);
    int collected = 0;
    for (int round = 1; round <= 10; ++round)
      for (const char* phase : {"collect_f", "collect_mde"}) {
        const int count = std::string(phase) == "collect_f" ? c.collect_f : c.collect_mde;
        for (int k = 0; k < count; ++k) {
          const GoalSeeds g = collection_goal(seed, round, phase, k);
          EXPECT_FALSE(test_values.count(goal_values(g, c))) << "round " << round << " " << phase << " goal " << k;
          EXPECT_FALSE(test_planner_seeds.count(g.planner)) << "round " << round << " " << phase << " goal " << k;
          all_seeds.insert({g.goal, g.planner});
          seeds_drawn += 2;
          ++collected;
        }
      }
    EXPECT_EQ(collected, 10 * (c.collect_f + c.collect_mde));
    for (int round = 1; round <= 10; ++round)
      for (FitPurpose p : {FitPurpose::EffectModels, FitPurpose::MdeSplit, FitPurpose::Mdes}) {
        all_seeds.insert(fitting_seed(seed, round, p));
        ++seeds_drawn;
      }
    EXPECT_EQ(all_seeds.size(), seeds_drawn) << "seed " << seed << ": two goals or fits share a seed";
  }
}

TEST(GoalSeeds, CollectionTasksFollowThePaper) {
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(collection_goal(0, 1, "collect_f", k).task, TaskKind::WaterInBox);  // D_f teaches Pour
    EXPECT_EQ(collection_goal(0, 1, "collect_mde", k).task, k % 2 ? TaskKind::WaterInBox : TaskKind::BoxAtLocation);
  }
  EXPECT_THROW(collection_goal(0, 1, "test", 0), std::invalid_argument);
  // The test goals do not depend on the round: they are one set, planned every round.
  EXPECT_EQ(test_goal(5, TaskKind::WaterInBox, 3).goal, test_goal(5, TaskKind::WaterInBox, 3).goal);
  EXPECT_NE(test_goal(5, TaskKind::WaterInBox, 3).goal, test_goal(6, TaskKind::WaterInBox, 3).goal);
}

}  // namespace
}  // namespace decant::planning
