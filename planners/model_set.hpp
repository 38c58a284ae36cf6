// Planning: the models the planner uses for each skill in one phase of the experiment:
// the effect model (prior, then learned), its GP deviation estimator, and their files.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/plugin/registry.hpp"
#include "planners/execution.hpp"
#include "planners/experiment.hpp"
#include "planners/planner.hpp"

namespace decant::planning {

// models/manifest.json as written by ModelSet::write_manifest, checked field by field.
struct ManifestEntry {
  std::string model, model_file;                    // the effect model type and its file ("" if analytic)
  std::string deviation_estimator, deviation_file;  // both empty when the skill has no MDE
  std::string model_options = "{}";
  double beta = 1, d_max = 0.1;                     // the precondition the experiment used
};
struct Manifest {
  int round = 1;
  std::map<std::string, ManifestEntry> skills;
};
// Throws std::invalid_argument naming the source and the field: unknown keys, wrong
// types, values out of range, file names that leave the manifest's folder.
Manifest parse_manifest(const std::string& text, const std::string& source);

class ModelSet {
 public:
  ModelSet(const ExperimentConfig& config, const plugin::PluginRegistry& registry);

  // Before any data: a learned skill uses its initial model, the others their model.
  void use_initial_models();
  // Fits every skill's model that needs data on that skill's transitions (at least two),
  // saves it under dir/round_<r>/ and uses it from now on.
  void fit_effect_models(const std::map<std::string, std::vector<Transition>>& data, std::uint64_t seed,
                         const std::filesystem::path& dir, int round);
  // Fits the skill's MDE on the deviations of its current model over `train`, saves it and
  // reports its error on `validation`.
  MdeValidation fit_mde(const std::string& skill, const std::vector<Transition>& train,
                        const std::vector<Transition>& validation, std::uint64_t seed,
                        const std::filesystem::path& dir, int round);

  // The planner's view: every configured skill with its current model (and MDE, if any).
  std::vector<SkillEntry> entries(bool with_deviation_estimators) const;
  // M(s, params) of the skill's current model for one transition.
  HighLevelState predict(const std::string& skill, const Transition& t) const;
  // d(s', M(s, params)) of the skill's current model on one transition.
  double deviation_of(const std::string& skill, const Transition& t) const;

  // models/manifest.json: which files hold each skill's model and MDE, so that
  // `decant plan --models DIR` can load them.
  void write_manifest(const std::filesystem::path& path, int round) const;
  void load_manifest(const std::filesystem::path& path);

 private:
  struct Slot {
    SkillConfig config;
    std::shared_ptr<plugin::ModelInstance> effect, deviation;
    std::string effect_file, deviation_file;
  };
  plugin::ModelInstance create(const std::string& type, const std::string& skill, const std::string& options) const;
  Slot& slot(const std::string& skill);
  const Slot& slot(const std::string& skill) const;

  const ExperimentConfig& config_;
  const plugin::PluginRegistry& registry_;
  std::vector<Slot> slots_;
};

}  // namespace decant::planning
