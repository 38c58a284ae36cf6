// Planning: variants of the experiment run side by side over the same seeds (a study per
// variant, DIR/<variant>/seed_S/), and each variant against the first, the baseline, on
// the same goals: per round, task and planner the paired difference of plan found and
// success with Newcombe's interval and the exact McNemar p.
//
// A variant is a JSON file in the format of `decant experiment --config`, laid over the
// base configuration (the defaults, or the study's --config) as a JSON merge patch
// (RFC 7386): objects merge key by key, any other value replaces the base's. Its name is
// the file's stem (baseline.json: "baseline").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "planners/study.hpp"

namespace decant::planning {

struct Variant {
  std::string name{};       // the file's stem: its folder in the study's
  std::string file{};       // as given
  std::string overrides{};  // the file's JSON object, compact
  ExperimentConfig config;  // the base with the overrides laid over it
};

// The variant in `path` over `base`. Throws std::invalid_argument (exit 2 at the command
// line) naming the file and the field: not readable, not a JSON object, a setting out of
// its range, `seed` (a study sets the seeds), or a name that is no plain file stem.
Variant load_variant(const std::string& path, const ExperimentConfig& base);
// Every variant of `paths` (at least one; the first is the baseline), with distinct names.
std::vector<Variant> load_variants(const std::vector<std::string>& paths, const ExperimentConfig& base);

// A variant's row of one round, task and planner (its study's row).
struct VariantRow {
  std::string variant{};
  StudyRow row{};
};

// A variant minus the baseline on the same goals of one round, task and planner. Paired
// only where every goal of that row is in both, with the same goal values (the goals and
// the planners' sampler seeds derive from the seed, the task and the goal's index, so a
// variant that changes neither has the baseline's goals); otherwise `paired` is false,
// `unpaired` says why and no difference is given.
struct VariantComparison {
  std::string variant{}, baseline{};
  int round = 1;
  std::string task{}, planner{};
  std::string metric{};  // "plan_found", "success" (over all goals), "success_both_planned"
  bool paired = false;
  std::string unpaired{};  // why not ("" when paired)
  int unmatched = 0;       // goals in one of the two only, or with other goal values
  PairedEstimate estimate{};
};

struct VariantsResults {
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> variants;  // the first is the baseline
  std::vector<VariantRow> rows;
  std::vector<VariantComparison> comparisons;
  double seconds = 0;
};

// The statistics of the variants' studies (in the order of `names`; all over `seeds`).
VariantsResults aggregate_variants(const std::vector<std::string>& names, const std::vector<StudyResults>& studies,
                                   int bootstrap_resamples, std::uint64_t bootstrap_seed);

struct VariantsConfig {
  std::vector<Variant> variants;  // the first is the baseline
  std::vector<std::uint64_t> seeds;
  int bootstrap_resamples = 10000;
  std::uint64_t bootstrap_seed = 0;
  int seeds_at_once = 0;  // as StudyConfig's
};

// Runs (or resumes) each variant's study in out_dir/<name>/ (study files included) with
// the registry of the same index, then writes out_dir/variants.json, variants.csv,
// variants.md and variants.png. Byte-identical for any team size and on resume.
VariantsResults run_variants(const VariantsConfig& config, const std::string& out_dir,
                             const std::vector<const plugin::PluginRegistry*>& registries,
                             const ExperimentObserver& observer = {}, Team& team = solo_team());

// The files' texts. variants_markdown reads every number from variants.json's text and
// throws std::invalid_argument naming a missing field.
std::string variants_json_text(const VariantsConfig& config, const VariantsResults& results);
std::string variants_csv(const VariantsResults& results);
std::string variants_markdown(const std::string& variants_json);
// The table printed at the end of the command.
std::string format_variants(const VariantsResults& results);

}  // namespace decant::planning
