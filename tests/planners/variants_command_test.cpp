// `decant study --variants` as a user runs it: a bad variant file is refused before any
// work (exit 2, naming the file and the field), and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/engine/test_support.hpp"

namespace decant {
namespace {

namespace fs = std::filesystem;

TEST(StudyVariantsCommand, ABadVariantFileExitsTwoNamingTheFileAndFieldAndWritesNothing) {
  const fs::path dir = testing::temporary_directory("variants-command");
  std::ofstream(dir / "baseline.json") << "{}";
  std::ofstream(dir / "beta.json") << R"({"skills": {"move_pourer": {"beta": 200}}})";
  std::ofstream(dir / "typo.json") << R"({"planner": {"max_expansion": 3}})";
  std::ofstream(dir / "broken.json") << R"({"simulator": tru})";
  const fs::path out = dir / "out";
  const auto run = [&](const std::string& variants) {
    return testing::run_command(testing::decant_binary() + " study --config tests/planners/small_experiment.json" +
                                " --seeds 0 --variants " + variants + " --out " + out.string());
  };
  const std::string baseline = (dir / "baseline.json").string();
  const struct {
    std::string file, field;
  } cases[] = {{"beta.json", "skills.move_pourer.beta"},
               {"typo.json", "max_expansion"},
               {"broken.json", "broken.json"},
               {"missing.json", "missing.json"}};
  for (const auto& c : cases) {
    const auto r = run(baseline + "," + (dir / c.file).string());
    EXPECT_EQ(r.exit_code, 2) << c.file << ": " << r.output;
    EXPECT_NE(r.output.find((dir / c.file).string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.field), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.file;
  }
  // The same name twice.
  const auto twice = run(baseline + "," + baseline);
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_NE(twice.output.find("'baseline'"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace decant
