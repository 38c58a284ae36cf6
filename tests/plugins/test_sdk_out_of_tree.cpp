// The SDK as an author outside the repository uses it: `cmake --install` this build into
// a temporary prefix, build plugins/examples/tilt (the code of PLUGINS.md) as a separate
// CMake project against it, then load and run the new skill with the installed decant.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/plugins/command_runner.hpp"
#include "tests/plugins/plugin_test_support.hpp"

namespace decant::plugin {
namespace {

namespace fs = std::filesystem;
using test::quote;
using test::run_command;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The fenced block that follows "<!-- file: PATH -->" in PLUGINS.md.
std::string block_in_guide(const std::string& guide, const std::string& path) {
  const std::size_t marker = guide.find("<!-- file: " + path + " -->");
  if (marker == std::string::npos) return "(no block for " + path + ")";
  const std::size_t begin = guide.find('\n', guide.find("```", marker)) + 1;
  return guide.substr(begin, guide.find("\n```", begin) + 1 - begin);
}

class SdkOutOfTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("decant_sdk_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Runs a build step, failing the test with its output when it fails.
  void step(const std::string& command) {
    const test::CommandResult r = run_command(command + " >" + quote((root_ / "step.log").string()));
    ASSERT_EQ(r.exit_code, 0) << command << "\n" << read_text(root_ / "step.log") << r.err;
  }

  fs::path root_;
};

TEST_F(SdkOutOfTree, GuideShowsExactlyTheExampleThatIsBuilt) {
  const std::string guide = read_text("PLUGINS.md");
  for (const char* file : {"plugins/examples/tilt/CMakeLists.txt", "plugins/examples/tilt/tilt.cpp"})
    EXPECT_EQ(block_in_guide(guide, file), read_text(file)) << file;
}

TEST_F(SdkOutOfTree, ExamplePluginBuildsAgainstTheInstalledSdkAndRuns) {
  const fs::path prefix = root_ / "prefix", build = root_ / "tilt-build";
  const std::string cmake = quote(DECANT_CMAKE_COMMAND);
  ASSERT_NO_FATAL_FAILURE(step(cmake + " --install " + quote(test::build_dir()) + " --prefix " + quote(prefix.string())));
  ASSERT_TRUE(fs::exists(prefix / "include/decant/decant_skill.hpp"));
  ASSERT_NO_FATAL_FAILURE(step(cmake + " -S plugins/examples/tilt -B " + quote(build.string()) +
                               " -DCMAKE_PREFIX_PATH=" + quote(prefix.string()) +
                               " -DCMAKE_CXX_COMPILER=" + quote(DECANT_CXX_COMPILER) + " -DCMAKE_BUILD_TYPE=Release"));
  ASSERT_NO_FATAL_FAILURE(step(cmake + " --build " + quote(build.string())));
  const std::string plugin = (build / "tilt.so").string();
  ASSERT_TRUE(fs::exists(plugin));

  // The installed binary finds its built-in plugins next to itself and loads the new one.
  const std::string decant = "env -u DECANT_PLUGIN_PATH " + quote((prefix / "bin/decant").string());
  const test::CommandResult listing = run_command(decant + " plugins --json --plugin " + quote(plugin));
  ASSERT_EQ(listing.exit_code, 0) << listing.err;
  const nlohmann::json list = nlohmann::json::parse(listing.out);
  EXPECT_TRUE(list["errors"].empty()) << listing.out;
  std::map<std::string, std::string> library_of;
  for (const auto& s : list["skills"]) library_of[s["name"]] = s["library"];
  EXPECT_EQ(library_of["tilt"], fs::canonical(plugin).string());
  EXPECT_EQ(library_of["move_pourer"].rfind(fs::canonical(prefix).string(), 0), 0u) << library_of["move_pourer"];

  const test::CommandResult run = run_command(decant + " run-skill scenes/pour_water.json --plugin " + quote(plugin) +
                                              " --skill tilt --param theta_d=0.3 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["skill"], "tilt");
  EXPECT_EQ(out["version"], "0.1.0");
  EXPECT_TRUE(out["terminated"].get<bool>());
  EXPECT_NEAR(out["s"]["theta"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(out["s_next"]["theta"].get<double>(), 0.3, 0.005);
  EXPECT_NEAR(out["s_next"]["x"].get<double>(), out["s"]["x"].get<double>(), 1e-6);
}

}  // namespace
}  // namespace decant::plugin
