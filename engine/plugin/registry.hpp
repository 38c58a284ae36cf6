// Plugin host: finds and loads plugin libraries (dlopen, ABI handshake, checks of every
// registered struct) and answers which skills, effect models and tasks exist.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/plugin/effect_model.hpp"
#include "engine/plugin/load_probe.hpp"
#include "engine/plugin/skill.hpp"
#include "engine/plugin/task_type.hpp"

namespace decant::plugin {

// A library that could not be loaded (or not completely); nothing of it is registered.
struct LoadError {
  std::string library;  // path as given or found
  std::string reason;
  std::string message() const { return library + ": " + reason; }
};

// Folders of the plugins shipped with the running binary: <bindir>/plugins in the build
// tree, <prefix>/lib/decant/plugins when installed (those that exist).
std::vector<std::string> builtin_plugin_folders();
// The folders of DECANT_PLUGIN_PATH (colon-separated; empty entries skipped).
std::vector<std::string> plugin_path_from_environment();

// Whether a library's load is first tried in a child process (engine/plugin/load_probe.hpp):
// libraries of DECANT_PLUGIN_PATH and those named by the user are; the built-in ones,
// shipped with the binary, are not.
enum class Probe { none, child };

// Libraries are opened with dlopen(RTLD_NOW | RTLD_LOCAL) and never closed, so every
// handle the registry gives out stays valid for the life of the process. A library is
// loaded whole or not at all; a failure is recorded in errors() and loading goes on.
// References returned by skill() and friends last until the next load(); the handles
// themselves are cheap to copy and stay valid for good.
class PluginRegistry {
 public:
  // The built-in folders, then DECANT_PLUGIN_PATH, then `extra_paths` (files or folders);
  // the last two probed.
  static PluginRegistry with_default_plugins(const std::vector<std::string>& extra_paths = {});

  // A file is loaded as a library; a folder's *.so files are loaded in name order.
  // Returns false when something failed (see errors()). Loading one file twice is a no-op.
  // With Probe::child a library that crashes, exits or hangs while loading in the probe is
  // a failed library (its reason says which) and is never loaded into this process.
  bool load(const std::string& path, Probe probe = Probe::none);
  bool load_library(const std::string& file, Probe probe = Probe::none);
  // The probe's time limit (load_probe.hpp, kProbeSeconds by default).
  void set_probe_seconds(double seconds) { probe_seconds_ = seconds; }
  // Registers the skills and models of code already in this process (e.g. classes of the
  // Python module) through the checks a library's entry point passes; `origin` is their
  // library() in listings and messages, and may be used once. Returns false when
  // anything was refused (see errors()); then nothing of it is registered.
  using EntryPoint = std::function<decant_status(const decant_registrar*, decant_error*)>;
  bool register_in_process(const std::string& origin, const EntryPoint& entry_point);

  const std::vector<std::string>& libraries() const { return libraries_; }
  const std::vector<LoadError>& errors() const { return errors_; }
  const std::vector<Skill>& skills() const { return skills_; }
  const std::vector<ModelType>& model_types() const { return model_types_; }
  const std::vector<TaskType>& task_types() const { return task_types_; }

  const Skill* find_skill(const std::string& name) const;
  // Throws std::invalid_argument listing the known skills.
  const Skill& skill(const std::string& name) const;
  const ModelType* find_model_type(const std::string& name) const;
  const ModelType& model_type(const std::string& name) const;
  const TaskType* find_task_type(const std::string& name) const;
  // Throws std::invalid_argument listing the registered tasks.
  const TaskType& task_type(const std::string& name) const;
  // The model types of this kind serving `skill_name`: those registered for it first, then
  // the generic ("*") ones, each group by increasing cost.
  std::vector<ModelType> model_types_for(const std::string& skill_name, ModelKind kind) const;

 private:
  void fail(const std::string& library, const std::string& reason);
  bool register_entry_point(const std::string& library, const EntryPoint& entry_point);

  double probe_seconds_ = kProbeSeconds;
  std::vector<std::string> libraries_, attempted_;
  std::vector<LoadError> errors_;
  std::vector<Skill> skills_;
  std::vector<ModelType> model_types_;
  std::vector<TaskType> task_types_;
};

}  // namespace decant::plugin
