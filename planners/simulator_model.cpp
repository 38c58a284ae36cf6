#include "planners/simulator_model.hpp"

namespace decant::planning {

SimulatorModel::SimulatorModel(const SceneDef& scene, int threads, ReconstructionSettings reconstruction)
    : sim_(scene, threads), reconstruction_(sim_, reconstruction) {}

SimulatorModel::Prediction SimulatorModel::predict(const plugin::Skill& skill, const State& from,
                                                   std::span<const double> params) {
  sim_.set_state(from);
  Prediction p;
  p.outcome = plugin::run_skill(sim_, skill, params);
  p.state = std::make_shared<const State>(sim_.state());
  return p;
}

EdgeSimulator::Outcome SimulatorModel::simulate(const plugin::Skill& skill, const State& from,
                                                std::span<const double> params) {
  Prediction p = predict(skill, from, params);
  return {p.outcome.s_next, std::move(p.state), p.outcome.steps};
}

std::optional<HighLevelState> SimulatorModel::predict_from(const plugin::Skill& skill, const HighLevelState& s,
                                                           std::span<const double> params) {
  const std::optional<State> start = reconstruct(s);
  if (!start) return std::nullopt;
  return predict(skill, *start, params).outcome.s_next;
}

}  // namespace decant::planning
