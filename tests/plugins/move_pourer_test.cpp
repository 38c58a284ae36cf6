// Skill plugin move_pourer in the engine: reaches goals across its workspace within
// 0.005 m in 7 control periods, has no precondition that would hide a move the engine
// refuses (it times out short of the goal instead), samples within its bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/plugin/scene_info.hpp"
#include "engine/plugin/skill_runner.hpp"
#include "tests/plugins/plugin_test_support.hpp"

namespace decant::plugin {
namespace {

// 7 waypoints of 8 steps each, then one step to see the goal reached (or fewer, when the
// last step of the last period is already within 0.005 m).
constexpr unsigned kStepsToArrive = 7 * 8 + 1;
// The time-out: 7 waypoint periods and 5 more.
constexpr unsigned kTimeOutSteps = 12 * 8;

TEST(MovePourer, ReachesGoalsAcrossTheWorkspaceWithin5mmInSevenPeriods) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& skill = registry.skill("move_pourer");
  // Reaching is kinematic, so an empty pourer keeps this fast; the water is tested below.
  SceneDef scene = test::pour_water_with_pourer_at(0, 0.03);
  scene.fluid_blocks.clear();
  Simulation sim(scene);
  const double x_lo = skill.params()[0].lower, x_hi = skill.params()[0].upper;
  const double z_lo = skill.params()[1].lower, z_hi = skill.params()[1].upper;
  // Corners of the parameter box (but the one inside the target) and its centre, one
  // move after the other, each path clear of the target.
  const std::vector<std::vector<double>> goals{
      {x_lo, z_hi}, {x_hi, z_hi}, {(x_lo + x_hi) / 2, (z_lo + z_hi) / 2}, {x_lo, z_lo}, {0.2, z_lo}};
  for (const std::vector<double>& goal : goals) {
    const SkillOutcome run = run_skill(sim, skill, goal);
    EXPECT_TRUE(run.terminated) << goal[0] << ", " << goal[1];
    EXPECT_EQ(run.rejected_moves, 0u);
    EXPECT_LT(std::hypot(run.s_next.x - goal[0], run.s_next.z - goal[1]), 0.005) << goal[0] << ", " << goal[1];
    EXPECT_NEAR(run.s_next.theta, run.s.theta, 1e-6);
    EXPECT_LE(run.steps, kStepsToArrive) << "a fixed number of waypoints, whatever the length";
    EXPECT_GT(run.steps, kStepsToArrive - 8);
  }
}

TEST(MovePourer, ShortMovesKeepTheWaterAndLongFastOnesSpillItOnceTheyStop) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& skill = registry.skill("move_pourer");
  struct Lost {
    double at_termination, half_a_second_later;
  };
  const auto lost = [&](std::vector<double> goal) {
    Simulation sim(test::pour_water_with_pourer_at(0, 0.03));
    for (int k = 0; k < 100; ++k) sim.step();  // settle, as the experiment does
    const SkillOutcome run = run_skill(sim, skill, goal);
    EXPECT_LT(std::hypot(run.s_next.x - goal[0], run.s_next.z - goal[1]), 0.005);
    for (int k = 0; k < 50; ++k) sim.step();
    return Lost{run.s.w_cc - run.s_next.w_cc, run.s.w_cc - sim.high_level_state().w_cc};
  };
  // A 0.2 m lift (0.36 m/s) against the full diagonal of the goal box (1.4 m/s): the
  // sloshing water leaves the pourer after the skill has terminated (s' is measured then).
  EXPECT_LT(lost({0.0, 0.23}).half_a_second_later, 0.005);
  const Lost diagonal = lost({0.5, 0.63});
  EXPECT_GT(diagonal.half_a_second_later, 0.1);
  EXPECT_LT(diagonal.at_termination, diagonal.half_a_second_later / 2);
}

TEST(MovePourer, AMoveIntoTheTargetIsRefusedByTheEngineNotByAPrecondition) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& skill = registry.skill("move_pourer");
  SceneDef scene = test::pour_water_with_pourer_at(0, 0.03);
  scene.fluid_blocks.clear();
  Simulation sim(scene);
  const decant_scene_info info = make_scene_info(sim.model());
  const std::vector<double> into_target{0.5, 0.03};  // the target's own place
  ASSERT_TRUE(skill.precondition(info, sim.high_level_state(), into_target));
  const SkillOutcome run = run_skill(sim, skill, into_target);
  EXPECT_GT(run.rejected_moves, 0u);
  EXPECT_EQ(run.steps, kTimeOutSteps) << "it keeps trying until the time-out";
  // Stopped where the pourer's wall meets the target's (2 collision distances apart).
  const double touching = info.target_position[0] - info.target_inner_size[0] / 2 - info.target_wall_thickness -
                          info.pourer_inner_size[0] / 2 - info.pourer_wall_thickness;
  EXPECT_LT(run.s_next.x, touching);
  EXPECT_GT(run.s_next.x, touching - 0.02);
  EXPECT_NEAR(run.s_next.z, 0.03, 1e-6);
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
  const double width = skill.params()[0].upper - skill.params()[0].lower;
  EXPECT_GE(x_min, skill.params()[0].lower);
  EXPECT_LE(x_max, skill.params()[0].upper);
  EXPECT_LT(x_min, skill.params()[0].lower + 0.05 * width);
  EXPECT_GT(x_max, skill.params()[0].upper - 0.05 * width);
}

TEST(SkillRunner, ClampsIncrementsToTheSpeedLimitsKeepingTheDirection) {
  const Model model(test::pour_water_with_pourer_at(0, 0.03));
  const double v = model.max_step_translation(), w = model.max_step_rotation();
  const PoseIncrement inc = clamp_to_speed_limits({0.3 * v, 2.0 * v, -2 * w, false}, model);
  EXPECT_NEAR(std::hypot(inc.dx, inc.dz), v, 1e-6);
  EXPECT_NEAR(inc.dx / inc.dz, 0.3 / 2.0, 1e-5);
  EXPECT_NEAR(inc.dtheta, -w, 1e-6);
  const PoseIncrement small = clamp_to_speed_limits({0.1 * v, -0.2 * v, 0.5 * w, false}, model);
  EXPECT_FLOAT_EQ(small.dx, static_cast<float>(0.1 * v));
  EXPECT_FLOAT_EQ(small.dz, static_cast<float>(-0.2 * v));
  EXPECT_FLOAT_EQ(small.dtheta, static_cast<float>(0.5 * w));
}

}  // namespace
}  // namespace decant::plugin
