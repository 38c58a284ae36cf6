// Planning: the trade-off curve. The paper reports one (beta, d_max); here the test goals
// of finished experiments are planned again with their fitted models (no refitting, no new
// data) for a grid of beta and of d_max scales, every plan found is executed, and
// plan-found is set against success given a plan. Control, planned without model
// preconditions, is the point the experiment itself measured.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "planners/study.hpp"

namespace decant::planning {

struct TradeOffConfig {
  std::vector<double> betas{0, 0.5, 1, 2, 3};
  std::vector<double> d_max_scales{0.5, 1, 2};  // times each skill's configured d_max
  std::vector<std::uint64_t> seeds;             // of a study's folder; empty: every finished seed
  int threads = 0;                              // engine threads (0: the experiments')
  int bootstrap_resamples = 10000;
  std::uint64_t bootstrap_seed = 0;
};

// One point of the curve for one task, pooled over the seeds.
struct TradeOffPoint {
  std::string task{};
  bool preconditions = true;  // false: the control
  double beta = kNaN, d_max_scale = kNaN;
  int seeds = 0, goals = 0;
  RateEstimate plan_found{}, success_given_plan{};
};

struct TradeOffResults {
  int round = 0;                      // whose fitted models and test goals
  std::vector<std::uint64_t> seeds;   // used
  std::vector<std::string> skipped;   // folders that are not finished experiments
  std::vector<TradeOffPoint> points;  // per task: the grid (beta-major), then control
  double seconds = 0;
};

// `dir` is a study's folder (seed_S/ inside) or one experiment's folder. Each point's
// goals are kept in <seed folder>/trade_off/ (resumable, shared over the team like the
// experiment's); writes trade_off.json, trade_off.csv and trade_off.png into `dir`.
// Throws std::invalid_argument when no finished experiment is found.
TradeOffResults run_trade_off(const std::string& dir, const TradeOffConfig& config,
                              const plugin::PluginRegistry& registry, const ExperimentObserver& observer = {},
                              Team& team = solo_team());

std::string format_trade_off(const TradeOffResults& results);

}  // namespace decant::planning
