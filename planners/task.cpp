#include "planners/task.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

namespace decant::planning {

Task::Task(std::shared_ptr<const plugin::TaskInstance> instance, std::vector<double> goal)
    : instance_(std::move(instance)), goal_(std::move(goal)) {}

std::string Task::describe() const { return instance_->describe(goal_); }
bool Task::is_goal(const HighLevelState& s) const { return instance_->is_goal(goal_, s); }
bool Task::reached(const HighLevelState& s, const decant_observation& measured) const {
  return instance_->is_goal(goal_, s, &measured);
}
double Task::heuristic(const HighLevelState& s) const { return instance_->heuristic(goal_, s); }

std::string task_title(const std::string& name) {
  std::string title;
  bool word_start = true;
  for (char c : name) {
    if (c == '-' || c == '_') {
      word_start = true;
      continue;
    }
    title.push_back(word_start ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c);
    word_start = false;
  }
  return title;
}

std::vector<std::string> TaskSettings::names() const {
  std::set<std::string> all(test.begin(), test.end());
  all.insert(collect_f.begin(), collect_f.end());
  all.insert(collect_mde.begin(), collect_mde.end());
  return {all.begin(), all.end()};
}

TaskSet::TaskSet(const plugin::PluginRegistry& registry, const decant_scene_info& scene, const TaskSettings& settings,
                 const std::string& source)
    : registry_(registry), scene_(scene), settings_(settings), source_(source) {
  // Unknown names and bad options fail here, before any work.
  for (const auto& entry : settings_.options) shared(entry.first);
  for (const std::string& name : settings_.names()) shared(name);
}

std::shared_ptr<const plugin::TaskInstance> TaskSet::shared(const std::string& name) const {
  if (auto it = instances_.find(name); it != instances_.end()) return it->second;
  const plugin::TaskType* type = registry_.find_task_type(name);
  if (!type) {
    try {
      registry_.task_type(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source_ + ": tasks: " + e.what());
    }
  }
  const auto options = settings_.options.find(name);
  try {
    return instances_[name] = type->create(scene_, options == settings_.options.end() ? "{}" : options->second);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source_ + ": tasks.options." + name + "." + e.what());
  }
}

const plugin::TaskInstance& TaskSet::instance(const std::string& name) const { return *shared(name); }

Task TaskSet::with_goal(const std::string& name, std::vector<double> goal) const {
  std::shared_ptr<const plugin::TaskInstance> task = shared(name);
  task->check_goal(goal);
  return Task(std::move(task), std::move(goal));
}

Task TaskSet::sampled(const std::string& name, std::uint64_t seed) const {
  std::shared_ptr<const plugin::TaskInstance> task = shared(name);
  std::vector<double> goal = task->sample_goal(seed);
  return Task(std::move(task), std::move(goal));
}

}  // namespace decant::planning
