// Experiment configurations and manifests: every number range-checked before any work.
// The reproducers: timeout_seconds 0, a reversed box goal region, a share region [2, 5], max_spill -1,
// weight -1 and d_max -1 were accepted; 4294967297 wrapped to 1; bad mde_options or
// model_options failed only after 7-10 s of collection; a manifest "d_max": "big" was
// accepted; a scene with time_step 1e30 aborted `experiment` in Embree.
#include <gtest/gtest.h>

#include "engine/plugin/registry.hpp"
#include "planners/experiment.hpp"
#include "planners/model_set.hpp"
#include "tests/engine/built_plugins.hpp"
#include "tests/reliability/reliability_support.hpp"

namespace decant::planning {
namespace {

using nlohmann::json;
using testing::TempDir;

std::string refusal(const std::string& text) {
  try {
    parse_experiment_config(text, "hostile.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLimits, OutOfRangeValuesAreRefusedNamingTheField) {
  const struct {
    const char* config;
    const char* field;
  } cases[] = {
      {R"({"planner": {"timeout_seconds": 0}})", "planner.timeout_seconds"},
      {R"({"tasks": {"test": []}})", "tasks.test: expected a non-empty array of task names"},
      {R"({"tasks": {"options": {"water-in-box": 0.3}}})", "tasks.options.water-in-box: expected a JSON object"},
      {R"({"tasks": {"test": ["water-in-box", "water-in-box"]}})", "tasks.test: lists 'water-in-box' twice"},
      {R"({"tasks": {"box_goals": [0, 1]}})", "tasks.box_goals: unknown key"},
      {R"({"planner": {"weight": -1}})", "planner.weight"},
      {R"({"skills": {"pour": {"d_max": -1}}})", "skills.pour.d_max"},
      {R"({"skills": {"pour": {"beta": 1e300}}})", "skills.pour.beta"},
      {R"({"rounds": 4294967297})", "rounds: must be in 1..100"},
      {R"({"threads": 4294967297})", "threads"},
      {R"({"collect_f": 4294967297})", "collect_f"},
      {R"({"test_goals": -1})", "test_goals"},
      {R"({"execution": {"settle_steps": 1e9}})", "execution.settle_steps: expected an integer"},
      {R"({"planner": {"samples_per_skill": 100000, "max_expansions": 10000}})", "planner: samples_per_skill x"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(c.config);
    EXPECT_NE(message.find(std::string("hostile.json: ") + c.field), std::string::npos) << c.config << "\n" << message;
  }
  EXPECT_EQ(refusal(R"({"tasks": {"options": {"water-in-box": {"pour_point": [0.5, 0.1]}}}, "threads": 1})"), "");
  // The task keys of the releases before task plugins (old output folders) become options.
  const ExperimentConfig legacy = parse_experiment_config(
      R"({"tasks": {"box_x": [0.0, 0.5], "water_share": [0.2, 0.3], "max_spill": 0.02}})", "old.json");
  EXPECT_EQ(json::parse(legacy.tasks.options.at("box-at-location")), json::parse(R"({"x": [0.0, 0.5], "max_spill": 0.02})"));
  EXPECT_EQ(json::parse(legacy.tasks.options.at("water-in-box")),
            json::parse(R"({"share": [0.2, 0.3], "max_spill": 0.02})"));
  // Found by fuzz_experiment_config: 1e400 is out_of_range for the JSON parser, not parse_error.
  EXPECT_NE(refusal(R"({"planner": {"weight": 1001e308}})").find("hostile.json: not valid JSON"), std::string::npos);
}

TEST(ConfigLimits, BadModelOptionsFailBeforeAnyCollection) {
  ExperimentConfig mde = default_experiment_config();
  mde.mde_options = R"({"nu": 7})";
  EXPECT_THROW(
      try { ModelSet(mde.skill_models(), testing::built_plugins()); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("mde_options"), std::string::npos) << e.what();
        throw;
      },
      std::invalid_argument);
  ExperimentConfig forest = default_experiment_config();
  forest.skills.back().model_options = R"({"treez": 3})";
  EXPECT_THROW(
      try { ModelSet(forest.skill_models(), testing::built_plugins()); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("skills.pour.model_options"), std::string::npos) << e.what();
        throw;
      },
      std::invalid_argument);

  const TempDir dir("config-options");
  const std::string config = testing::write_text(dir / "bad.json", R"({"mde_options": {"restarts": -3}})");
  const auto r = testing::run_command(testing::decant_binary() + " experiment --config " + config + " --out " +
                                      (dir / "out").string());
  testing::expect_bad_input(r, {"mde_options", "restarts"});
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "progress")) << "no goal was collected";

  // Task options are the task plugin's to check; it does so before any goal.
  const std::string tasks = testing::write_text(
      dir / "tasks.json", R"({"tasks": {"options": {"box-at-location": {"x": [0.2, -0.3]}}}})");
  const auto t = testing::run_command(testing::decant_binary() + " experiment --config " + tasks + " --out " +
                                      (dir / "tasks_out").string());
  testing::expect_bad_input(t, {"tasks.json: tasks.options.box-at-location.x: expected [a, b] with a <= b"});
  EXPECT_FALSE(std::filesystem::exists(dir / "tasks_out" / "progress")) << "no goal was collected";
}

// Naming a deviation estimator where an effect model belongs is the user's mistake (exit 2,
// naming the field), not the internal error the planner would meet asking it to predict.
TEST(ConfigLimits, AModelOfTheWrongKindIsBadInput) {
  ExperimentConfig swapped = default_experiment_config();
  swapped.skills.back().model = swapped.mde_model;
  EXPECT_THROW(
      try { ModelSet(swapped.skill_models(), testing::built_plugins()); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("skills.pour.model: 'gaussian_process_mde' is not an effect model"),
                  std::string::npos)
            << e.what();
        throw;
      },
      std::invalid_argument);

  const TempDir dir("config-kind");
  const std::string config =
      testing::write_text(dir / "kind.json", R"({"mde_model": "random_forest"})");
  const auto r = testing::run_command(testing::decant_binary() + " experiment --config " + config + " --out " +
                                      (dir / "out").string());
  testing::expect_bad_input(r, {"mde_model", "'random_forest' is not an MDE"});
}

TEST(ConfigLimits, AnExperimentOnAnAbortingSceneExitsTwo) {
  const TempDir dir("config-scene");
  json scene = testing::shipped_scene();
  scene["solver"]["time_step"] = 1e30;
  const std::string scene_path = testing::write_text(dir / "dt.json", scene.dump());
  const std::string config = testing::write_text(dir / "c.json", json{{"scene", scene_path}}.dump());
  testing::expect_bad_input(testing::run_command(testing::decant_binary() + " experiment --config " + config +
                                                 " --out " + (dir / "out").string()),
                            {"dt.json", "solver.time_step"});
}

std::string manifest_refusal_text(const std::string& text) {
  try {
    parse_manifest(text, "manifest.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string manifest_refusal(const json& manifest) { return manifest_refusal_text(manifest.dump()); }

json written_manifest() {
  return json::parse(R"({"round": 1, "skills": {"pour": {"beta": 1.0, "d_max": 0.3,
      "deviation_estimator": "gaussian_process_mde", "deviation_file": "round_1/pour.gp.model",
      "model": "random_forest", "model_file": "round_1/pour.random_forest.model", "model_options": {}}}})");
}

TEST(ManifestLimits, EveryFieldIsCheckedByTypeAndRange) {
  EXPECT_EQ(manifest_refusal(written_manifest()), "");
  json big = written_manifest();
  big["skills"]["pour"]["d_max"] = "big";
  EXPECT_NE(manifest_refusal(big).find("manifest.json: skills.pour.d_max: expected a number"), std::string::npos);
  json negative = written_manifest();
  negative["skills"]["pour"]["beta"] = -1;
  EXPECT_NE(manifest_refusal(negative).find("manifest.json: skills.pour.beta: must be in"), std::string::npos);
  json escape = written_manifest();
  escape["skills"]["pour"]["model_file"] = "../../elsewhere.model";
  EXPECT_NE(manifest_refusal(escape).find("skills.pour.model_file: must be a path inside"), std::string::npos);
  json absolute = written_manifest();
  absolute["skills"]["pour"]["deviation_file"] = "/etc/passwd";
  EXPECT_NE(manifest_refusal(absolute).find("skills.pour.deviation_file"), std::string::npos);
  json unknown = written_manifest();
  unknown["skills"]["pour"]["d_maxx"] = 1;
  EXPECT_NE(manifest_refusal(unknown).find("skills.pour.d_maxx: unknown key"), std::string::npos);
  json round = written_manifest();
  round["round"] = 4294967297ull;
  EXPECT_NE(manifest_refusal(round).find("round"), std::string::npos);
  EXPECT_NE(manifest_refusal_text(R"({"round": 11e308})").find("manifest.json: not valid JSON"), std::string::npos);
  json lonely = written_manifest();
  lonely["skills"]["pour"]["deviation_file"] = "";
  EXPECT_NE(manifest_refusal(lonely).find("come together"), std::string::npos);
}

TEST(ManifestLimits, PlanExitsTwoOnAForgedManifest) {
  const TempDir dir("manifest");
  std::filesystem::create_directories(dir / "models");
  json m = written_manifest();
  m["skills"]["pour"]["d_max"] = "big";
  testing::write_text(dir / "models" / "manifest.json", m.dump());
  // The folder is read as an experiment's: its config.json (here the defaults) and its models.
  testing::write_text(dir / "config.json", experiment_config_to_json(default_experiment_config()));
  testing::expect_bad_input(testing::run_command(testing::decant_binary() +
                                                 " plan --task water-in-box --goal 0.3 --models " + dir.path.string()),
                            {"manifest.json", "skills.pour.d_max"});
}

}  // namespace
}  // namespace decant::planning
