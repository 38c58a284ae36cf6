// The analytic models of models/kinematic: their predictions, and where the kinematic
// MovePourer model is right and wrong (measured by running move_pourer in the engine).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/plugin/effect_model.hpp"
#include "engine/plugin/skill_runner.hpp"
#include "tests/plugins/plugin_test_support.hpp"

namespace decant::plugin {
namespace {

TEST(KinematicMovePourer, PoseBecomesTheGoalAndWaterStays) {
  const PluginRegistry registry = test::builtin_registry();
  const ModelInstance model = registry.model_type("kinematic_move_pourer").create("move_pourer", 2);
  const std::vector<HighLevelState> s{{0, 0.03, 0.02, 0.9, 0.05}, {0.1, 0.4, 0, 0.6, 0.3}};
  const std::vector<double> params{-0.2, 0.5, 0.15, 0.45};
  const std::vector<HighLevelState> next = model.predict(s, params);
  ASSERT_EQ(next.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(next[i].x, params[2 * i]);
    EXPECT_DOUBLE_EQ(next[i].z, params[2 * i + 1]);
    EXPECT_DOUBLE_EQ(next[i].theta, s[i].theta);
    EXPECT_DOUBLE_EQ(next[i].w_cc, s[i].w_cc);
    EXPECT_DOUBLE_EQ(next[i].w_tc, s[i].w_tc);
  }
}

TEST(PourPrior, ShareMovedGrowsLinearlyFromNoneAtTheLowestAngleToAllOnItsSide) {
  const PluginRegistry registry = test::builtin_registry();
  const ModelInstance model = registry.model_type("pour_prior").create("pour", 1);
  const std::vector<HighLevelState> s(3, HighLevelState{0.12, 0.47, 0.0, 0.8, 0.1});
  const double middle = (0.45 + M_PI / 2) / 2;
  const std::vector<HighLevelState> next = model.predict(s, std::vector<double>{0.45, middle, 2.0});
  EXPECT_NEAR(next[0].w_tc, 0.1, 1e-12);
  EXPECT_NEAR(next[1].w_cc, 0.4, 1e-12);  // half of the pourer's water at the middle of the range
  EXPECT_NEAR(next[1].w_tc, 0.5, 1e-12);
  EXPECT_NEAR(next[2].w_cc, 0.0, 1e-12);  // beyond pi / 2: all of it
  for (const HighLevelState& n : next) {
    EXPECT_NEAR(n.w_cc + n.w_tc, 0.9, 1e-12);  // nothing spills
    EXPECT_DOUBLE_EQ(n.x, 0.12);
    EXPECT_DOUBLE_EQ(n.theta, 0.0);
  }
}

// The kinematic model's deviation d(s', M(s, a)) on one move_pourer run in the engine.
double kinematic_error(double start_x, double start_z, double goal_x, double goal_z) {
  const PluginRegistry registry = test::builtin_registry();
  Simulation sim(test::pour_water_with_pourer_at(start_x, start_z));
  for (int k = 0; k < 100; ++k) sim.step();  // settle, as the experiment does
  const std::vector<double> goal{goal_x, goal_z};
  const SkillOutcome run = run_skill(sim, registry.skill("move_pourer"), goal);
  EXPECT_TRUE(run.terminated);  // within 0.005 m, or at the time-out
  const ModelInstance model = registry.model_type("kinematic_move_pourer").create("move_pourer", 2);
  return deviation(run.s_next, model.predict(run.s, goal));
}

TEST(KinematicMovePourer, ErrorIsThePoseToleranceForAFreeMoveAndLargeForABlockedOne) {
  // A short move ends within move_pourer's 0.005 m with all the water; a move into the
  // target is refused by the engine where the walls meet, 0.25 m short of its goal, and
  // the crash sloshes water out.
  const double free_error = kinematic_error(0.2, 0.03, 0.15, 0.03);
  const double blocked_error = kinematic_error(0.0, 0.03, 0.5, 0.03);
  EXPECT_LT(free_error, 0.006);
  EXPECT_GT(blocked_error, 0.2) << "far beyond the paper's d_max (0.08) for MovePourer";
}

}  // namespace
}  // namespace decant::plugin
