// Planning: best-first (weighted A*) search over high-level states with sampled skill
// parameters, effect models from the registry, and model preconditions mu + beta sigma < d_max.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/plugin/effect_model.hpp"
#include "engine/plugin/skill.hpp"
#include "planners/task.hpp"

namespace decant::planning {

// An effect model the planner may use for a skill, with the deviation estimator (MDE)
// that defines its precondition (none: the precondition is unknown).
struct SkillModel {
  std::shared_ptr<const plugin::ModelInstance> effect;
  std::shared_ptr<const plugin::ModelInstance> deviation;
  double cost = 1;  // of one prediction; the cheapest valid model is chosen
  std::string name() const { return effect->type().name(); }
};

struct SkillEntry {
  plugin::Skill skill;
  std::vector<SkillModel> models;  // any order; the planner sorts by cost
  double beta = 1.0;               // precondition: mu + beta * sigma < d_max
  double d_max = 0.1;
};

struct PlannerSettings {
  double weight = 10.0;            // f = g + weight * h (the authors' water runs)
  int samples_per_skill = 100;     // parameters sampled per skill and expansion
  int max_expansions = 100;
  int max_depth = 6;               // plan length limit
  double timeout_seconds = 80.0;   // a safety cap: results are deterministic unless it hits
  double duplicate_distance = 0.03;  // L2 in state space to a closed node
  bool use_preconditions = true;
  std::uint64_t seed = 0;
};

struct PlanStep {
  std::string skill, model;
  std::vector<double> params;
  HighLevelState predicted;
  // The MDE's prediction for this edge (NaN when no MDE was consulted).
  double deviation_mean = std::numeric_limits<double>::quiet_NaN();
  double deviation_std = std::numeric_limits<double>::quiet_NaN();
};

struct PlanResult {
  bool found = false;
  std::vector<PlanStep> steps;
  int expansions = 0, generated = 0;
  int refused_by_preconditions = 0;  // edges dropped because no model's precondition held
  // Per skill: edges that passed the skill's precondition (and, with preconditions on,
  // were checked against the model preconditions), and those of them refused.
  std::map<std::string, int> checked_by_skill, refused_by_skill;
  double seconds = 0;
  bool timed_out = false;
  std::string reason;  // why no plan: "expansion limit", "time-out", "search exhausted"
};

PlanResult plan(const Task& task, const HighLevelState& start, const std::vector<SkillEntry>& skills,
                const decant_scene_info& scene, const PlannerSettings& settings);

// Whether (s, params) lies in the model's precondition: mu + beta * sigma < d_max.
inline bool inside_precondition(const plugin::Deviation& d, double beta, double d_max) {
  return d.mean + beta * d.std < d_max;
}

}  // namespace decant::planning
