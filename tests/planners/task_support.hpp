// Tests that plan: goals of the paper's two tasks from the built task plugin (plugins/tasks/).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/plugin/registry.hpp"
#include "planners/task.hpp"
#include "tests/engine/test_support.hpp"

namespace decant::planning::test {

inline const plugin::PluginRegistry& task_plugins() {
  static const plugin::PluginRegistry registry = [] {
    plugin::PluginRegistry r;
    r.load(testing::build_dir() + "/bin/plugins/decant_tasks.so");
    return r;
  }();
  return registry;
}

// The tasks of `settings` (the built-in tasks read no scene facts).
inline TaskSet test_tasks(const TaskSettings& settings = {}) {
  decant_scene_info scene{};
  scene.struct_size = sizeof scene;
  return TaskSet(task_plugins(), scene, settings, "test");
}

// A goal of a registered task with these options (a JSON object).
inline Task make_test_task(const std::string& name, std::vector<double> goal, const std::string& options = "{}") {
  TaskSettings settings;
  if (options != "{}") settings.options[name] = options;
  return test_tasks(settings).with_goal(name, std::move(goal));
}
inline Task box(double x, double z) { return make_test_task("box-at-location", {x, z}); }
inline Task water(double share) { return make_test_task("water-in-box", {share}); }

}  // namespace decant::planning::test
