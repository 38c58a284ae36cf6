#include "engine/plugin/skill_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/plugin/plugin_error.hpp"
#include "engine/plugin/scene_info.hpp"

namespace decant::plugin {

PoseIncrement clamp_to_speed_limits(const ControlCommand& command, const Model& model) {
  const double max_translation = model.max_step_translation(), max_rotation = model.max_step_rotation();
  const double length = std::hypot(command.dx, command.dz);
  const double scale = length > max_translation ? max_translation / length : 1.0;
  return {static_cast<float>(command.dx * scale), static_cast<float>(command.dz * scale),
          static_cast<float>(std::clamp(command.dtheta, -max_rotation, max_rotation))};
}

std::vector<double> complete_params(const Skill& skill, const std::vector<std::optional<double>>& given,
                                    const decant_scene_info& scene, const HighLevelState& s, std::uint64_t seed) {
  std::vector<double> params(given.size());
  for (std::size_t i = 0; i < given.size(); ++i) params[i] = given[i].value_or(0);
  if (std::all_of(given.begin(), given.end(), [](const auto& v) { return v.has_value(); })) return params;
  const std::uint32_t tries = 100;
  const std::vector<double> samples = skill.sample(scene, s, seed, tries);
  std::optional<std::vector<double>> first;
  for (std::uint32_t t = 0; t < tries; ++t) {
    std::vector<double> candidate = params;
    for (std::size_t i = 0; i < given.size(); ++i)
      if (!given[i]) candidate[i] = samples[t * given.size() + i];
    if (!first) first = candidate;
    if (skill.precondition(scene, s, candidate)) return candidate;
  }
  return *first;
}

SkillOutcome run_skill(Simulation& sim, const Skill& skill, std::span<const double> params,
                       const SkillStepObserver& observer, double budget_seconds) {
  const auto start = std::chrono::steady_clock::now();
  const decant_scene_info scene = make_scene_info(sim.model());
  SkillOutcome outcome;
  outcome.s = sim.high_level_state();
  outcome.params.assign(params.begin(), params.end());
  SkillController controller = skill.start(scene, outcome.s, params);
  ObservationBuffer observation(sim.model());
  for (std::uint32_t k = 0; k < skill.max_steps() && !outcome.terminated; ++k) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > budget_seconds) {
      char budget[32];
      std::snprintf(budget, sizeof budget, "%g", budget_seconds);
      throw PluginError(skill.library(), DECANT_ERROR,
                        "plugin " + skill.library() + ": skill '" + skill.name() + "': the execution ran past its " +
                            budget + " s wall-clock budget at step " + std::to_string(k) + " (max_steps " +
                            std::to_string(skill.max_steps()) + ")");
    }
    HighLevelState s = outcome.s;
    if (k > 0 || controller.observes()) {
      const Measurement m = sim.measure();
      if (k > 0) s = high_level_state(sim.model(), m);
      controller.observe(observation.update(sim.state(), m, s), k);
    }
    const ControlCommand command = controller.step(s, k);
    SkillStep step{k, clamp_to_speed_limits(command, sim.model()), true};
    step.accepted = sim.step(step.increment);
    if (!step.accepted) ++outcome.rejected_moves;
    outcome.steps = k + 1;
    outcome.terminated = command.done;
    if (observer) observer(sim, step);
  }
  controller.finish();
  const Measurement m = sim.measure();
  outcome.s_next = high_level_state(sim.model(), m);
  outcome.spilled = m.spilled;
  return outcome;
}

}  // namespace decant::plugin
