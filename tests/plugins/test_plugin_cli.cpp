// `decant plugins` and `decant run-skill` as a user runs them: the listing, one skill
// run printed as JSON, and the exit codes and messages of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/plugins/command_runner.hpp"
#include "tests/plugins/plugin_test_support.hpp"

namespace decant::plugin {
namespace {

using test::run_command;

std::string decant() { return test::quote(test::build_dir() + "/bin/decant"); }

TEST(PluginsCommand, ListsBothSkillsAndTheKinematicModels) {
  const test::CommandResult r = run_command("env -u DECANT_PLUGIN_PATH " + decant() + " plugins --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json listing = nlohmann::json::parse(r.out);
  std::map<std::string, nlohmann::json> skills, models;
  for (const auto& s : listing["skills"]) skills[s["name"]] = s;
  for (const auto& m : listing["models"]) models[m["name"]] = m;
  ASSERT_TRUE(skills.count("move_pourer") && skills.count("pour")) << r.out;
  EXPECT_EQ(skills["move_pourer"]["params"].size(), 2u);
  EXPECT_EQ(skills["move_pourer"]["params"][0]["name"], "x_d");
  EXPECT_NE(skills["pour"]["library"].get<std::string>().find("decant_pour.so"), std::string::npos);
  ASSERT_TRUE(models.count("kinematic_move_pourer") && models.count("pour_prior")) << r.out;
  EXPECT_EQ(models["kinematic_move_pourer"]["skill"], "move_pourer");
  EXPECT_EQ(models["kinematic_move_pourer"]["kind"], "effect");
  EXPECT_TRUE(listing["errors"].empty()) << r.out;

  const test::CommandResult text = run_command("env -u DECANT_PLUGIN_PATH " + decant() + " plugins");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("skill move_pourer 2.0.0"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("x_d in [0, 0.5]"), std::string::npos) << text.out;
}

TEST(PluginsCommand, BadPluginIsReportedOnStderrAndTheListingStillWorks) {
  const std::string broken = test::broken_plugin("old_abi_version");
  const test::CommandResult r = run_command(decant() + " plugins --plugin " + test::quote(broken));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("old_abi_version.so: built for plugin ABI version 0"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("skill pour"), std::string::npos);
}

TEST(RunSkillCommand, MovePourerPrintsTheTransitionAsJson) {
  const test::CommandResult r = run_command(decant() + " run-skill scenes/pour_water.json --skill move_pourer "
                                                       "--param x_d=0.05 --param z_d=0.08 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["skill"], "move_pourer");
  EXPECT_DOUBLE_EQ(out["params"]["x_d"].get<double>(), 0.05);
  EXPECT_NEAR(out["s"]["z"].get<double>(), 0.03, 1e-6);  // the scene's start pose
  EXPECT_LT(std::hypot(out["s_next"]["x"].get<double>() - 0.05, out["s_next"]["z"].get<double>() - 0.08), 0.005);
  EXPECT_TRUE(out["terminated"].get<bool>());
  EXPECT_GT(out["steps"].get<int>(), 0);
}

TEST(RunSkillCommand, MissingParametersAreSampledWithTheSeed) {
  const auto sampled_z = [&](int seed) {
    const test::CommandResult r =
        run_command(decant() + " run-skill scenes/pour_water.json --skill move_pourer --param x_d=0.0 --seed " +
                    std::to_string(seed) + " --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json out = nlohmann::json::parse(r.out);
    EXPECT_EQ(out["sampled_params"], nlohmann::json::array({"z_d"}));
    return out["params"]["z_d"].get<double>();
  };
  const double z = sampled_z(3);
  EXPECT_GE(z, 0.03);
  EXPECT_LE(z, 0.63);
  EXPECT_DOUBLE_EQ(sampled_z(3), z);
}

TEST(RunSkillCommand, BadInputExitsTwoWithAMessage) {
  const std::string run = decant() + " run-skill scenes/pour_water.json --quiet ";
  const test::CommandResult unknown = run_command(run + "--skill juggle");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no skill named 'juggle'"), std::string::npos) << unknown.err;

  const test::CommandResult out_of_bounds = run_command(run + "--skill move_pourer --param x_d=5 --param z_d=0.1");
  EXPECT_EQ(out_of_bounds.exit_code, 2);
  EXPECT_NE(out_of_bounds.err.find("parameter x_d = 5 is outside [0, 0.5]"), std::string::npos) << out_of_bounds.err;

  const test::CommandResult bad_name = run_command(run + "--skill pour --param angle=1.5");
  EXPECT_EQ(bad_name.exit_code, 2);
  EXPECT_NE(bad_name.err.find("has no parameter 'angle' (it has: theta_d)"), std::string::npos) << bad_name.err;

  // The scene starts far from the pour region.
  const test::CommandResult refused = run_command(run + "--skill pour --param theta_d=1.5");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("precondition of skill 'pour' does not hold"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace decant::plugin
