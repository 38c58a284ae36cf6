// Skill plugin move_pourer in the engine: reaches goals across its workspace within
// 0.005 m, carries water over moderate moves without spilling, samples within its bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/plugin/scene_info.hpp"
#include "engine/plugin/skill_runner.hpp"
#include "tests/plugins/plugin_test_support.hpp"

namespace decant::plugin {
namespace {

TEST(MovePourer, ReachesGoalsAcrossTheWorkspaceWithin5mm) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& skill = registry.skill("move_pourer");
  // Reaching is kinematic, so an empty pourer keeps this fast; the water is tested below.
  SceneDef scene = test::pour_water_with_pourer_at(0, 0.03);
  scene.fluid_blocks.clear();
  Simulation sim(scene);
  const decant_scene_info info = make_scene_info(sim.model());
  const double x_lo = skill.params()[0].lower, x_hi = skill.params()[0].upper;
  const double z_lo = skill.params()[1].lower, z_hi = skill.params()[1].upper;
  // The corners of the parameter box and its centre, one move after the other.
  const std::vector<std::vector<double>> goals{
      {x_hi, z_hi}, {x_lo, z_hi}, {x_lo, z_lo}, {x_hi, z_lo}, {(x_lo + x_hi) / 2, (z_lo + z_hi) / 2}};
  for (const std::vector<double>& goal : goals) {
    ASSERT_TRUE(skill.precondition(info, sim.high_level_state(), goal)) << goal[0] << ", " << goal[1];
    const SkillOutcome run = run_skill(sim, skill, goal);
    EXPECT_TRUE(run.terminated) << goal[0] << ", " << goal[1];
    EXPECT_EQ(run.rejected_moves, 0u);
    EXPECT_LT(std::hypot(run.s_next.x - goal[0], run.s_next.z - goal[1]), 0.005) << goal[0] << ", " << goal[1];
    EXPECT_NEAR(run.s_next.theta, run.s.theta, 1e-6);
    EXPECT_LT(run.steps, skill.max_steps());
  }
}

TEST(MovePourer, ModerateMovesSpillLessThanOnePercent) {
  const PluginRegistry registry = test::builtin_registry();
  Simulation sim(test::pour_water_with_pourer_at(0, 0.03));
  // 0.2 m up and across: the kind of move a plan strings together.
  const SkillOutcome run = run_skill(sim, registry.skill("move_pourer"), std::vector<double>{0.1, 0.2});
  EXPECT_TRUE(run.terminated);
  EXPECT_LT(std::hypot(run.s_next.x - 0.1, run.s_next.z - 0.2), 0.005);
  EXPECT_LT(run.spilled, 0.01);
  EXPECT_GT(run.s_next.w_cc, 0.99);
}

TEST(MovePourer, PreconditionRefusesTiltedPourerAndPathsThroughTheTarget) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& skill = registry.skill("move_pourer");
  const Model model(test::pour_water_with_pourer_at(0, 0.03));
  const decant_scene_info info = make_scene_info(model);
  EXPECT_TRUE(skill.precondition(info, {0, 0.03, 0, 1, 0}, std::vector<double>{0.2, 0.03}));
  EXPECT_FALSE(skill.precondition(info, {0, 0.03, 0.5, 1, 0}, std::vector<double>{0.2, 0.03}));
  // From above the target straight down into it (a start outside the skill's workspace).
  EXPECT_FALSE(skill.precondition(info, {0.55, 0.6, 0, 1, 0}, std::vector<double>{0.2, 0.03}));
}

TEST(MovePourer, SamplerIsSeededAndStaysWithinBounds) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& skill = registry.skill("move_pourer");
  const Model model(test::pour_water_with_pourer_at(0, 0.03));
  const decant_scene_info info = make_scene_info(model);
  const HighLevelState s{0, 0.03, 0, 1, 0};
  const std::vector<double> a = skill.sample(info, s, 11, 200), b = skill.sample(info, s, 11, 200);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, skill.sample(info, s, 12, 200));
  double x_min = 1e9, x_max = -1e9;
  for (std::size_t i = 0; i < a.size(); i += 2) {
    x_min = std::min(x_min, a[i]);
    x_max = std::max(x_max, a[i]);
  }
  // 200 uniform samples cover the range: each end within 5% of its width (p < 1e-4 to fail).
  EXPECT_LT(x_min, skill.params()[0].lower + 0.05 * 0.5);
  EXPECT_GT(x_max, skill.params()[0].upper - 0.05 * 0.5);
}

TEST(SkillRunner, ClampsIncrementsToTheSpeedLimitsKeepingTheDirection) {
  const Model model(test::pour_water_with_pourer_at(0, 0.03));
  const PoseIncrement inc = clamp_to_speed_limits({0.03, 0.04, -1.0, false}, model);
  EXPECT_NEAR(std::hypot(inc.dx, inc.dz), model.max_step_translation(), 1e-7);
  EXPECT_NEAR(inc.dx / inc.dz, 0.75, 1e-5);
  EXPECT_NEAR(inc.dtheta, -model.max_step_rotation(), 1e-7);
  const PoseIncrement small = clamp_to_speed_limits({0.001, -0.002, 0.01, false}, model);
  EXPECT_FLOAT_EQ(small.dx, 0.001f);
  EXPECT_FLOAT_EQ(small.dz, -0.002f);
  EXPECT_FLOAT_EQ(small.dtheta, 0.01f);
}

}  // namespace
}  // namespace decant::plugin
