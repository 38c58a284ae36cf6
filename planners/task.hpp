// Planning: the paper's two tasks as goal tests and heuristics on the high-level state:
// BoxAtLocation (bring the pourer to (x_d, z_d)) and WaterInBox (pour a share V).
#pragma once

#include <memory>
#include <random>
#include <string>

#include "engine/measure.hpp"

namespace decant::planning {

// The fraction of all water in neither container, as the high-level state implies it.
inline double spilled(const HighLevelState& s) { return std::max(0.0, 1.0 - s.w_cc - s.w_tc); }

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string name() const = 0;      // "box-at-location", "water-in-box"
  virtual std::string describe() const = 0;  // the goal, for people
  virtual double goal_value(int k) const = 0;  // goal parameters (x_d, z_d) or (V)
  virtual int goal_size() const = 0;
  virtual bool is_goal(const HighLevelState& s) const = 0;
  // Estimated distance to the goal (not in actions: weighted by the planner).
  virtual double heuristic(const HighLevelState& s) const = 0;
};

struct TaskLimits {
  double tolerance = 0.05;  // BoxAtLocation: m; WaterInBox: share of all water
  double max_spill = 0.01;  // both: share of all water
};

class BoxAtLocation final : public Task {
 public:
  BoxAtLocation(double x_d, double z_d, TaskLimits limits = {});
  std::string name() const override { return "box-at-location"; }
  std::string describe() const override;
  double goal_value(int k) const override { return k == 0 ? x_d_ : z_d_; }
  int goal_size() const override { return 2; }
  bool is_goal(const HighLevelState& s) const override;
  double heuristic(const HighLevelState& s) const override;

 private:
  double x_d_, z_d_;
  TaskLimits limits_;
};

// Where the pourer's base should be to pour (the heuristic's target), in x and z: the
// centre of the pour skill's region in scenes/pour_water.json (plugins/pour/README.md).
struct PourPoint {
  double x = 0.29, z = 0.405;
};

class WaterInBox final : public Task {
 public:
  WaterInBox(double share, PourPoint pour_point, TaskLimits limits = {});
  std::string name() const override { return "water-in-box"; }
  std::string describe() const override;
  double goal_value(int) const override { return share_; }
  int goal_size() const override { return 1; }
  bool is_goal(const HighLevelState& s) const override;
  // The pourer's distance to the pour point (while the pourer holds water to pour) plus
  // |w_tc - V|, as in the authors' planner.
  double heuristic(const HighLevelState& s) const override;

 private:
  double share_;
  PourPoint pour_point_;
  TaskLimits limits_;
};

// Goal regions the tasks sample from (the paper: a 0.5 m x 0.6 m box; V ~ U(20%, 40%)).
// The box spans x from the pourer's start to the target's centre and z 0.6 m up from the
// start height (scenes/README.md says why).
struct GoalRegions {
  double x_min = 0.0, x_max = 0.5, z_min = 0.03, z_max = 0.63;
  double share_min = 0.20, share_max = 0.40;
};

enum class TaskKind { BoxAtLocation, WaterInBox };
TaskKind parse_task_kind(const std::string& name);  // throws std::invalid_argument
std::string task_kind_name(TaskKind kind);

// A task of this kind with its goal sampled from `regions` by `rng`.
std::unique_ptr<Task> sample_task(TaskKind kind, const GoalRegions& regions, const PourPoint& pour_point,
                                  const TaskLimits& limits, std::mt19937_64& rng);
// A task from explicit goal values ("x,z" or "V").
std::unique_ptr<Task> make_task(TaskKind kind, const std::vector<double>& goal, const PourPoint& pour_point,
                                const TaskLimits& limits);

}  // namespace decant::planning
