// Skill plugin pour: from inside its pour region it moves a clear share of the water into
// the target and returns upright; outside the region (or nearly empty) it refuses.
#include <gtest/gtest.h>

#include "engine/plugin/scene_info.hpp"
#include "engine/plugin/skill_runner.hpp"
#include "tests/plugins/plugin_test_support.hpp"

namespace decant::plugin {
namespace {

// The centre of the pour region in scenes/pour_water.json (plugins/pour/README.md).
constexpr double kRegionX = 0.125, kRegionZ = 0.47;

TEST(Pour, FromInsideTheRegionMovesWaterIntoTheTargetAndReturnsUpright) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& pour = registry.skill("pour");
  Simulation sim(test::pour_water_with_pourer_at(kRegionX, kRegionZ));
  const std::vector<double> theta_d{1.6};
  ASSERT_TRUE(pour.precondition(make_scene_info(sim.model()), sim.high_level_state(), theta_d));
  double deepest = 0;
  const SkillOutcome run =
      run_skill(sim, pour, theta_d, [&](const Simulation& s, const SkillStep&) {
        deepest = std::max(deepest, static_cast<double>(s.measure().controllable_pose.theta));
      });
  EXPECT_TRUE(run.terminated);
  EXPECT_EQ(run.rejected_moves, 0u);
  EXPECT_NEAR(deepest, 1.6, 1e-4);
  EXPECT_NEAR(run.s_next.theta, 0.0, 1e-4);
  EXPECT_NEAR(run.s_next.x, kRegionX, 1e-4);
  EXPECT_NEAR(run.s_next.z, kRegionZ, 1e-4);
  EXPECT_GT(run.s_next.w_tc, 0.3);  // a clear share in the target
  EXPECT_LT(run.s_next.w_cc, run.s.w_cc - 0.3);
  EXPECT_GT(run.s_next.w_tc, 2 * run.spilled);  // most of what left the pourer landed in the target
}

TEST(Pour, PreconditionRefusesOutsideTheRegionTiltedOrNearlyEmpty) {
  const PluginRegistry registry = test::builtin_registry();
  const Skill& pour = registry.skill("pour");
  const Model model(test::pour_water_with_pourer_at(0, 0.03));
  const decant_scene_info info = make_scene_info(model);
  const std::vector<double> theta_d{1.6};
  EXPECT_TRUE(pour.precondition(info, {kRegionX, kRegionZ, 0, 1, 0}, theta_d));
  EXPECT_FALSE(pour.precondition(info, {0, 0.03, 0, 1, 0}, theta_d));           // the start pose
  EXPECT_FALSE(pour.precondition(info, {kRegionX, 0.2, 0, 1, 0}, theta_d));     // too low: would hit the rim
  EXPECT_FALSE(pour.precondition(info, {-0.2, kRegionZ, 0, 1, 0}, theta_d));    // too far from the target
  EXPECT_FALSE(pour.precondition(info, {0.55, kRegionZ, 0, 1, 0}, theta_d));    // above the target itself
  EXPECT_FALSE(pour.precondition(info, {kRegionX, kRegionZ, 0.5, 1, 0}, theta_d));  // tilted
  EXPECT_FALSE(pour.precondition(info, {kRegionX, kRegionZ, 0, 0.04, 0}, theta_d)); // under 5% of the water
}

}  // namespace
}  // namespace decant::plugin
