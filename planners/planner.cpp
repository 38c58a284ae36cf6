#include "planners/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>

namespace decant::planning {
namespace {

struct Node {
  HighLevelState s;
  int parent = -1;
  int depth = 0;
  double g = 0, f = 0;
  PlanStep edge;  // how this node was reached
};

double state_distance(const HighLevelState& a, const HighLevelState& b) {
  const auto x = a.as_array(), y = b.as_array();
  double sum = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sum += (x[k] - y[k]) * (x[k] - y[k]);
  return std::sqrt(sum);
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a + 0x9e3779b97f4a7c15ull * (b + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::vector<PlanStep> backtrack(const std::vector<Node>& nodes, int index) {
  std::vector<PlanStep> steps;
  for (int k = index; nodes[k].parent >= 0; k = nodes[k].parent) steps.push_back(nodes[k].edge);
  std::reverse(steps.begin(), steps.end());
  return steps;
}

// The successors of `s` through one skill: sampled parameters that pass the skill's
// precondition, each predicted by the cheapest model whose precondition holds (or by the
// cheapest model at all when preconditions are off).
std::vector<PlanStep> successors(const SkillEntry& entry, const std::vector<const SkillModel*>& models,
                                 const HighLevelState& s, const decant_scene_info& scene,
                                 const PlannerSettings& settings, std::uint64_t seed, int& refused) {
  const plugin::Skill& skill = entry.skill;
  const std::size_t p = skill.num_params();
  const std::vector<double> samples =
      skill.sample(scene, s, seed, static_cast<std::uint32_t>(settings.samples_per_skill));
  std::vector<double> kept;
  for (int k = 0; k < settings.samples_per_skill; ++k) {
    const std::span<const double> params(samples.data() + k * p, p);
    if (skill.precondition(scene, s, params)) kept.insert(kept.end(), params.begin(), params.end());
  }
  const std::size_t n = p ? kept.size() / p : 0;
  std::vector<PlanStep> out;
  if (n == 0 || models.empty()) return out;
  const std::vector<HighLevelState> starts(n, s);
  std::vector<bool> assigned(n, false);
  out.resize(n);
  for (const SkillModel* model : models) {
    const std::vector<HighLevelState> next = model->effect->predict(starts, kept);
    std::vector<plugin::Deviation> deviations;
    if (model->deviation) deviations = model->deviation->predict_deviation(starts, kept);
    for (std::size_t k = 0; k < n; ++k) {
      if (assigned[k]) continue;
      const bool has_mde = !deviations.empty();
      if (settings.use_preconditions && (!has_mde || !inside_precondition(deviations[k], entry.beta, entry.d_max)))
        continue;
      PlanStep& step = out[k];
      step.skill = skill.name();
      step.model = model->name();
      step.params.assign(kept.begin() + k * p, kept.begin() + (k + 1) * p);
      step.predicted = next[k];
      if (has_mde) {
        step.deviation_mean = deviations[k].mean;
        step.deviation_std = deviations[k].std;
      }
      assigned[k] = true;
    }
    if (!settings.use_preconditions) break;  // the control plans with the cheapest model
  }
  std::vector<PlanStep> kept_steps;
  for (std::size_t k = 0; k < n; ++k) {
    if (assigned[k]) kept_steps.push_back(std::move(out[k]));
    else ++refused;
  }
  return kept_steps;
}

}  // namespace

PlanResult plan(const Task& task, const HighLevelState& start, const std::vector<SkillEntry>& skills,
                const decant_scene_info& scene, const PlannerSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  PlanResult result;
  // Each skill's models, cheapest first (stable: ties keep the configured order).
  std::vector<std::vector<const SkillModel*>> models(skills.size());
  for (std::size_t k = 0; k < skills.size(); ++k) {
    for (const SkillModel& m : skills[k].models) models[k].push_back(&m);
    std::stable_sort(models[k].begin(), models[k].end(),
                     [](const SkillModel* a, const SkillModel* b) { return a->cost < b->cost; });
  }

  std::vector<Node> nodes{{start, -1, 0, 0.0, settings.weight * task.heuristic(start), {}}};
  if (task.is_goal(start)) {
    result.found = true;
    result.seconds = elapsed();
    return result;
  }
  // Min-heap on (f, insertion order): deterministic ties.
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  open.push({nodes[0].f, 0});
  std::vector<int> closed;
  while (!open.empty()) {
    if (result.expansions >= settings.max_expansions) {
      result.reason = "expansion limit";
      break;
    }
    if (elapsed() > settings.timeout_seconds) {
      result.reason = "time-out";
      result.timed_out = true;
      break;
    }
    const int index = open.top().second;
    open.pop();
    const HighLevelState s = nodes[index].s;
    bool duplicate = false;
    for (int c : closed)
      if (state_distance(nodes[c].s, s) < settings.duplicate_distance) duplicate = true;
    if (duplicate) continue;
    closed.push_back(index);
    ++result.expansions;
    if (nodes[index].depth >= settings.max_depth) continue;
    for (std::size_t k = 0; k < skills.size(); ++k) {
      const std::uint64_t seed = mix(mix(settings.seed, static_cast<std::uint64_t>(index)), k);
      const int refused_before = result.refused_by_preconditions;
      std::vector<PlanStep> edges =
          successors(skills[k], models[k], s, scene, settings, seed, result.refused_by_preconditions);
      const int refused = result.refused_by_preconditions - refused_before;
      result.refused_by_skill[skills[k].skill.name()] += refused;
      result.checked_by_skill[skills[k].skill.name()] += refused + static_cast<int>(edges.size());
      for (PlanStep& edge : edges) {
        ++result.generated;
        Node child{edge.predicted, index, nodes[index].depth + 1, nodes[index].g + 1.0, 0.0, std::move(edge)};
        child.f = child.g + settings.weight * task.heuristic(child.s);
        const bool goal = task.is_goal(child.s);
        nodes.push_back(std::move(child));
        const int child_index = static_cast<int>(nodes.size()) - 1;
        if (goal) {  // the first goal node found ends the search
          result.found = true;
          result.steps = backtrack(nodes, child_index);
          result.seconds = elapsed();
          return result;
        }
        open.push({nodes[child_index].f, child_index});
      }
    }
  }
  if (result.reason.empty()) result.reason = "search exhausted";
  result.seconds = elapsed();
  return result;
}

}  // namespace decant::planning
