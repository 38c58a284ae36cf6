// The SDK as an author outside the repository uses it: `cmake --install` this build into
// a temporary prefix, build plugins/examples/shake (the code of PLUGINS.md) as a separate
// CMake project against it, then load and run the new skill with the installed decant.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/csv.hpp"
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
  for (const char* file : {"plugins/examples/shake/CMakeLists.txt", "plugins/examples/shake/shake.cpp"})
    EXPECT_EQ(block_in_guide(guide, file), read_text(file)) << file;
}

TEST_F(SdkOutOfTree, ExamplePluginBuildsAgainstTheInstalledSdkAndRuns) {
  const fs::path prefix = root_ / "prefix", build = root_ / "shake-build";
  const std::string cmake = quote(DECANT_CMAKE_COMMAND);
  ASSERT_NO_FATAL_FAILURE(step(cmake + " --install " + quote(test::build_dir()) + " --prefix " + quote(prefix.string())));
  ASSERT_TRUE(fs::exists(prefix / "include/decant/decant_skill.hpp"));
  ASSERT_NO_FATAL_FAILURE(step(cmake + " -S plugins/examples/shake -B " + quote(build.string()) +
                               " -DCMAKE_PREFIX_PATH=" + quote(prefix.string()) +
                               " -DCMAKE_CXX_COMPILER=" + quote(DECANT_CXX_COMPILER) + " -DCMAKE_BUILD_TYPE=Release"));
  ASSERT_NO_FATAL_FAILURE(step(cmake + " --build " + quote(build.string())));
  const std::string plugin = (build / "shake.so").string();
  ASSERT_TRUE(fs::exists(plugin));

  // The installed binary finds its built-in plugins next to itself and loads the new one.
  const std::string decant = "env -u DECANT_PLUGIN_PATH " + quote((prefix / "bin/decant").string());
  const test::CommandResult listing = run_command(decant + " plugins --json --plugin " + quote(plugin));
  ASSERT_EQ(listing.exit_code, 0) << listing.err;
  const nlohmann::json list = nlohmann::json::parse(listing.out);
  EXPECT_TRUE(list["errors"].empty()) << listing.out;
  std::map<std::string, std::string> library_of;
  for (const auto& s : list["skills"]) library_of[s["name"]] = s["library"];
  EXPECT_EQ(library_of["shake"], fs::canonical(plugin).string());
  EXPECT_EQ(library_of["move_pourer"].rfind(fs::canonical(prefix).string(), 0), 0u) << library_of["move_pourer"];

  const fs::path frames = root_ / "frames";
  const test::CommandResult run =
      run_command(decant + " run-skill scenes/pour_water.json --plugin " + quote(plugin) +
                  " --skill shake --param amplitude=0.02 --param frequency=2 --quiet --export-every 5 --export " +
                  quote(frames.string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  EXPECT_EQ(out["skill"], "shake");
  EXPECT_EQ(out["version"], "0.1.0");
  EXPECT_TRUE(out["terminated"].get<bool>());
  EXPECT_EQ(out["steps"].get<int>(), 100);  // two periods of 0.5 s at 0.01 s per step
  const double x0 = out["s"]["x"].get<double>();
  EXPECT_NEAR(out["s_next"]["x"].get<double>(), x0, 1e-4);  // back where it started
  // The exported poses swing by the amplitude: at 0.05 s spacing the peaks read sin(0.4 pi) a.
  const CsvTable poses = read_csv((frames / "measure.csv").string());
  double lowest = x0, highest = x0;
  for (const auto& row : poses.rows) {
    lowest = std::min(lowest, row[poses.column_index("x")]);
    highest = std::max(highest, row[poses.column_index("x")]);
  }
  EXPECT_EQ(poses.rows.size(), 21u);
  EXPECT_NEAR(highest - x0, 0.02 * std::sin(0.4 * std::numbers::pi), 5e-4);
  EXPECT_NEAR(x0 - lowest, 0.02 * std::sin(0.4 * std::numbers::pi), 5e-4);
}

}  // namespace
}  // namespace decant::plugin
