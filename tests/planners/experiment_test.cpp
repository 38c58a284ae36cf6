// The planning module in the engine: an executed MovePourer plan reaches its goal; a short
// experiment (few goals, a small scene) writes every output; and an interrupted run,
// resumed in the same folder, gives the same results as an uninterrupted one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/csv.hpp"
#include "engine/plugin/registry.hpp"
#include "engine/plugin/scene_info.hpp"
#include "engine/simulation.hpp"
#include "planners/execution.hpp"
#include "planners/experiment.hpp"
#include "planners/model_set.hpp"
#include "tests/engine/test_support.hpp"

namespace decant::planning {
namespace {

namespace fs = std::filesystem;

const plugin::PluginRegistry& registry() {
  static const plugin::PluginRegistry r = [] {
    plugin::PluginRegistry reg;
    reg.load(testing::build_dir() + "/bin/plugins");
    return reg;
  }();
  return r;
}

ExperimentConfig small_config() {
  ExperimentConfig c = default_experiment_config();
  c.scene = "tests/planners/small_pour.json";
  c.collect_f = 2;
  c.collect_mde = 4;
  c.test_goals = 2;
  c.planner.samples_per_skill = 20;
  c.planner.max_expansions = 20;
  c.execution.settle_steps = 10;
  c.mde_options = R"({"nu":2.5,"restarts":1})";
  for (SkillConfig& s : c.skills)
    if (s.name == "pour") s.model_options = R"({"trees":10,"max_depth":8})";
  return c;
}

TEST(Execution, AnExecutedMovePourerPlanReachesItsGoal) {
  ASSERT_TRUE(registry().errors().empty()) << registry().errors().front().message();
  ExperimentConfig config = small_config();
  ModelSet models(config, registry());
  models.use_initial_models();
  Simulation sim(load_scene_file(config.scene), 2);
  const decant_scene_info scene = plugin::make_scene_info(sim.model());
  const BoxAtLocation task(0.1, 0.35);
  PlannerSettings settings = config.planner;
  settings.use_preconditions = false;
  const PlanResult p = plan(task, sim.high_level_state(), models.entries(false), scene, settings);
  ASSERT_TRUE(p.found) << p.reason;
  EXPECT_EQ(p.steps.front().skill, "move_pourer");
  const Execution run = execute_plan(sim, registry(), p.steps, task, scene, config.execution);
  EXPECT_TRUE(run.success);
  EXPECT_LT(std::hypot(run.final_state.x - 0.1, run.final_state.z - 0.35), 0.05);
  ASSERT_EQ(run.transitions.size(), p.steps.size());
  EXPECT_TRUE(run.transitions.back().terminated);
  // Judged on the measured state: it is what the engine reports, not the prediction.
  EXPECT_EQ(run.final_state.x, sim.high_level_state().x);
}

// Everything in results.json except the timings.
nlohmann::json results_without_timings(const fs::path& dir) {
  std::ifstream in(dir / "results.json");
  nlohmann::json j = nlohmann::json::parse(in);
  for (auto& row : j["summary"]) {
    row.erase("median_plan_seconds");
    row.erase("mean_plan_seconds");
  }
  return j;
}

TEST(Experiment, ShortRunWritesEveryOutputAndResumesToTheSameResults) {
  ASSERT_TRUE(registry().errors().empty());
  const ExperimentConfig config = small_config();
  const fs::path whole = testing::temporary_directory("experiment-whole");
  const ExperimentResults results = run_experiment(config, whole.string(), registry());
  for (const char* name : {"config.json", "log.txt", "results.json", "results.csv", "mde_validation.json",
                           "figure4.png", "models/manifest.json", "datasets/round_1_collect_f_pour.csv",
                           "datasets/round_1_collect_mde_move_pourer.csv", "datasets/round_1_mde_train_move_pourer.csv"})
    EXPECT_TRUE(fs::exists(whole / name)) << name;
  ASSERT_EQ(results.summary.size(), 4u);  // 2 tasks x (ours, control)
  for (const SummaryRow& r : results.summary) EXPECT_EQ(r.goals, config.test_goals);
  const CsvTable pour = read_csv((whole / "datasets/round_1_collect_f_pour.csv").string());
  EXPECT_TRUE(pour.has_column("theta_d"));
  EXPECT_TRUE(pour.has_column("w_tc_next"));

  // Interrupt after the third goal (the observer throws), then resume in the same folder.
  const fs::path resumed = testing::temporary_directory("experiment-resumed");
  int goals = 0;
  ExperimentObserver interrupt;
  interrupt.advance = [&](int, const std::string&) {
    if (++goals == 3) throw std::runtime_error("interrupted");
  };
  EXPECT_THROW(run_experiment(config, resumed.string(), registry(), interrupt), std::runtime_error);
  EXPECT_FALSE(fs::exists(resumed / "results.json"));
  run_experiment(config, resumed.string(), registry());
  EXPECT_EQ(results_without_timings(resumed), results_without_timings(whole));
  for (const char* file : {"datasets/round_1_collect_mde_move_pourer.csv", "datasets/round_1_collect_f_pour.csv"}) {
    std::ifstream a(whole / file), b(resumed / file);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str()) << file;
  }
  // Another configuration in the same folder is refused rather than mixed in.
  ExperimentConfig other = config;
  other.seed = 99;
  EXPECT_THROW(run_experiment(other, resumed.string(), registry()), std::invalid_argument);
  fs::remove_all(whole);
  fs::remove_all(resumed);
}

TEST(Experiment, ConfigurationFilesAreValidatedFieldByField) {
  EXPECT_THROW(parse_experiment_config(R"({"colect_f": 3})", "c.json"), std::invalid_argument);
  try {
    parse_experiment_config(R"({"planner": {"weight": "heavy"}})", "c.json");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planner.weight"), std::string::npos) << e.what();
  }
  const ExperimentConfig c = parse_experiment_config(R"({"rounds": 2, "skills": {"pour": {"d_max": 0.25}}})", "c");
  EXPECT_EQ(c.rounds, 2);
  EXPECT_EQ(c.skills[1].d_max, 0.25);
  EXPECT_EQ(c.skills[0].d_max, 0.08);
  // Round trip.
  EXPECT_EQ(experiment_config_to_json(parse_experiment_config(experiment_config_to_json(c), "again")),
            experiment_config_to_json(c));
}

}  // namespace
}  // namespace decant::planning
