// The planner's search on a toy skill whose models are analytic: it follows the branch
// inside the model precondition, refuses edges with mu + beta sigma >= d_max, and the
// control (no preconditions) takes the shorter, unvalidated branch.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "decant_plugin.hpp"
#include "planners/planner.hpp"
#include "planners/task.hpp"

namespace decant::planning {
namespace {

// Skill "hop": moves the pourer by a in x. It samples only a = 1.0 and a = 0.5.
const decant_param_spec kHopParams[] = {{"a", -1.0, 1.0, "hop length"}};

decant_status sample_hops(void*, const decant_scene_info*, const decant_state*, uint64_t, uint32_t count,
                          double* out, decant_error*) {
  for (uint32_t k = 0; k < count; ++k) out[k] = k % 2 ? 0.5 : 1.0;
  return DECANT_OK;
}
decant_status always(void*, const decant_scene_info*, const decant_state*, const double*, int* holds, decant_error*) {
  *holds = 1;
  return DECANT_OK;
}
decant_status no_controller(void*, const decant_scene_info*, const decant_state*, const double*, void**,
                            decant_error* e) {
  decant::sdk::set_error(e, "toy skill: not executable");
  return DECANT_ERROR;
}
decant_status no_step(void*, const decant_state*, uint32_t, double*, int*, decant_error*) { return DECANT_ERROR; }
void no_destroy(void*) {}

decant_skill hop_skill() {
  decant_skill s{};
  s.abi_version = DECANT_PLUGIN_ABI_VERSION;
  s.struct_size = sizeof(decant_skill);
  s.name = "hop";
  s.version = "1";
  s.description = "toy";
  s.num_params = 1;
  s.params = kHopParams;
  s.max_steps = 1;
  s.sample_params = sample_hops;
  s.precondition = always;
  s.controller_create = no_controller;
  s.controller_step = no_step;
  s.controller_destroy = no_destroy;
  return s;
}

// Effect model: x' = x + a. Deviation estimator: the long hop is inaccurate (mu 0.5),
// the short one accurate (mu 0.01); sigma 0.01 for both.
decant_status create(void*, const char*, uint32_t, const char*, void** out, decant_error*) {
  *out = reinterpret_cast<void*>(1);
  return DECANT_OK;
}
void destroy(void*) {}
decant_status predict_hop(void*, uint32_t n, const decant_state* s, const double* p, decant_state* out, decant_error*) {
  for (uint32_t k = 0; k < n; ++k) {
    out[k] = s[k];
    out[k].x += p[k];
  }
  return DECANT_OK;
}
decant_status deviation_of_hop(void*, uint32_t n, const decant_state*, const double* p, double* mean, double* std,
                               decant_error*) {
  for (uint32_t k = 0; k < n; ++k) {
    mean[k] = p[k] > 0.9 ? 0.5 : 0.01;
    std[k] = 0.01;
  }
  return DECANT_OK;
}

decant_model_type model_type(const char* name, decant_model_kind kind) {
  decant_model_type t{};
  t.abi_version = DECANT_PLUGIN_ABI_VERSION;
  t.struct_size = sizeof(decant_model_type);
  t.name = name;
  t.version = "1";
  t.description = "toy";
  t.kind = kind;
  t.skill = "hop";
  t.cost = 1;
  t.needs_fit = 0;
  t.create = create;
  t.destroy = destroy;
  if (kind == DECANT_MODEL_EFFECT) t.predict = predict_hop;
  else t.predict_deviation = deviation_of_hop;
  return t;
}

std::vector<SkillEntry> hop_entries() {
  static const decant_skill skill = hop_skill();
  static const decant_model_type effect = model_type("hop_kinematic", DECANT_MODEL_EFFECT);
  static const decant_model_type mde = model_type("hop_mde", DECANT_MODEL_DEVIATION);
  SkillModel m{std::make_shared<plugin::ModelInstance>(plugin::ModelType(effect, "test").create("hop", 1)),
               std::make_shared<plugin::ModelInstance>(plugin::ModelType(mde, "test").create("hop", 1)), 1.0};
  return {SkillEntry{plugin::Skill(skill, "test"), {m}, 1.0, 0.1}};
}

const decant_scene_info kScene{};

TEST(Search, PreconditionsKeepThePlanOnTheAccurateBranch) {
  const BoxAtLocation task(1.0, 0.0);
  PlannerSettings settings;
  settings.samples_per_skill = 4;
  const PlanResult with = plan(task, {0, 0, 0, 1, 0}, hop_entries(), kScene, settings);
  ASSERT_TRUE(with.found) << with.reason;
  ASSERT_EQ(with.steps.size(), 2u);
  for (const PlanStep& s : with.steps) {
    EXPECT_DOUBLE_EQ(s.params[0], 0.5);
    EXPECT_LT(s.deviation_mean + s.deviation_std, 0.1);
  }
  EXPECT_NEAR(with.steps.back().predicted.x, 1.0, 1e-12);
  EXPECT_GT(with.refused_by_preconditions, 0);

  settings.use_preconditions = false;
  const PlanResult without = plan(task, {0, 0, 0, 1, 0}, hop_entries(), kScene, settings);
  ASSERT_TRUE(without.found);
  ASSERT_EQ(without.steps.size(), 1u);  // the long, inaccurate hop
  EXPECT_DOUBLE_EQ(without.steps[0].params[0], 1.0);
  EXPECT_EQ(without.refused_by_preconditions, 0);
}

TEST(Search, AnEdgeAtOrAboveDMaxIsRefused) {
  EXPECT_FALSE(inside_precondition({0.0625, 0.0625}, 1.0, 0.125));  // exactly d_max: outside
  EXPECT_FALSE(inside_precondition({0.05, 0.03}, 2.0, 0.1));
  EXPECT_TRUE(inside_precondition({0.05, 0.03}, 1.0, 0.1));
  // With d_max below even the accurate hop's mu + sigma, nothing can be planned.
  std::vector<SkillEntry> entries = hop_entries();
  entries[0].d_max = 0.02;
  PlannerSettings settings;
  settings.samples_per_skill = 4;
  const PlanResult r = plan(BoxAtLocation(1.0, 0.0), {0, 0, 0, 1, 0}, entries, kScene, settings);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.generated, 0);
  EXPECT_EQ(r.refused_by_preconditions, 4);
  EXPECT_EQ(r.refused_by_skill.at("hop"), 4);  // of the 4 edges checked, per skill
  EXPECT_EQ(r.checked_by_skill.at("hop"), 4);
  EXPECT_EQ(r.reason, "search exhausted");
}

TEST(Search, StopsAtTheExpansionLimitAndIsDeterministic) {
  PlannerSettings settings;
  settings.samples_per_skill = 4;
  settings.max_expansions = 3;
  settings.use_preconditions = false;
  const BoxAtLocation unreachable(0.25, 0.0);  // hops of 0.5 and 1.0 never land within 0.05
  const PlanResult a = plan(unreachable, {0, 0, 0, 1, 0}, hop_entries(), kScene, settings);
  EXPECT_FALSE(a.found);
  EXPECT_EQ(a.expansions, 3);
  EXPECT_EQ(a.reason, "expansion limit");
  const PlanResult b = plan(unreachable, {0, 0, 0, 1, 0}, hop_entries(), kScene, settings);
  EXPECT_EQ(a.generated, b.generated);
}

TEST(Tasks, GoalTestsAndHeuristicsOnHandMadeStates) {
  const BoxAtLocation box(0.1, 0.4);
  EXPECT_TRUE(box.is_goal({0.12, 0.43, 0, 1.0, 0.0}));       // 3.6 cm away
  EXPECT_FALSE(box.is_goal({0.15, 0.43, 0, 1.0, 0.0}));      // 5.8 cm away
  EXPECT_FALSE(box.is_goal({0.10, 0.40, 0, 0.98, 0.0}));     // 2% spilled
  EXPECT_TRUE(box.is_goal({0.10, 0.40, 0, 0.995, 0.0}));     // 0.5% spilled
  EXPECT_NEAR(box.heuristic({0.4, 0.0, 0, 1, 0}), 0.5, 1e-12);

  const WaterInBox water(0.3, PourPoint{0.1, 0.5});
  EXPECT_TRUE(water.is_goal({0, 0, 0, 0.70, 0.296}));
  EXPECT_FALSE(water.is_goal({0, 0, 0, 0.60, 0.36}));   // 6% too much
  EXPECT_FALSE(water.is_goal({0, 0, 0, 0.66, 0.32}));   // 2% spilled
  // Before pouring: the distance to the pour point plus the missing share.
  EXPECT_NEAR(water.heuristic({0.1, 0.1, 0, 1.0, 0.0}), 0.4 + 0.3, 1e-12);
  // At the pour point only the share remains; past the goal moving cannot help.
  EXPECT_NEAR(water.heuristic({0.1, 0.5, 0, 1.0, 0.0}), 0.3, 1e-12);
  EXPECT_NEAR(water.heuristic({0.9, 0.9, 0, 0.4, 0.6}), 0.3, 1e-12);
}

TEST(Tasks, SampledGoalsStayInTheirRegions) {
  std::mt19937_64 rng(7);
  const GoalRegions regions;
  for (int k = 0; k < 200; ++k) {
    const auto box = sample_task(TaskKind::BoxAtLocation, regions, {}, {}, rng);
    EXPECT_GE(box->goal_value(0), regions.x_min);
    EXPECT_LE(box->goal_value(0), regions.x_max);
    EXPECT_GE(box->goal_value(1), regions.z_min);
    EXPECT_LE(box->goal_value(1), regions.z_max);
    const auto water = sample_task(TaskKind::WaterInBox, regions, {}, {}, rng);
    EXPECT_GE(water->goal_value(0), 0.2);
    EXPECT_LE(water->goal_value(0), 0.4);
  }
  EXPECT_THROW(parse_task_kind("boxatlocation"), std::invalid_argument);
}

}  // namespace
}  // namespace decant::planning
