#include "planners/task.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace decant::planning {

BoxAtLocation::BoxAtLocation(double x_d, double z_d, TaskLimits limits) : x_d_(x_d), z_d_(z_d), limits_(limits) {}

std::string BoxAtLocation::describe() const {
  std::ostringstream out;
  out << "pourer at (" << x_d_ << ", " << z_d_ << ") within " << limits_.tolerance << " m, spill at most "
      << 100 * limits_.max_spill << "%";
  return out.str();
}

bool BoxAtLocation::is_goal(const HighLevelState& s) const {
  return std::hypot(s.x - x_d_, s.z - z_d_) < limits_.tolerance && spilled(s) <= limits_.max_spill;
}

double BoxAtLocation::heuristic(const HighLevelState& s) const { return std::hypot(s.x - x_d_, s.z - z_d_); }

WaterInBox::WaterInBox(double share, PourPoint pour_point, TaskLimits limits)
    : share_(share), pour_point_(pour_point), limits_(limits) {}

std::string WaterInBox::describe() const {
  std::ostringstream out;
  out << 100 * share_ << "% of the water in the target within " << 100 * limits_.tolerance << "%, spill at most "
      << 100 * limits_.max_spill << "%";
  return out.str();
}

bool WaterInBox::is_goal(const HighLevelState& s) const {
  return std::abs(s.w_tc - share_) < limits_.tolerance && spilled(s) <= limits_.max_spill;
}

double WaterInBox::heuristic(const HighLevelState& s) const {
  const double missing = std::abs(s.w_tc - share_);
  // Once enough has been poured (or nothing is left to pour) moving the pourer cannot help.
  const bool must_pour = s.w_tc + limits_.tolerance <= share_ && s.w_cc > 0;
  const double to_pour_point = must_pour ? std::hypot(s.x - pour_point_.x, s.z - pour_point_.z) : 0.0;
  return to_pour_point + missing;
}

TaskKind parse_task_kind(const std::string& name) {
  if (name == "box-at-location") return TaskKind::BoxAtLocation;
  if (name == "water-in-box") return TaskKind::WaterInBox;
  throw std::invalid_argument("unknown task '" + name + "' (known: box-at-location, water-in-box)");
}

std::string task_kind_name(TaskKind kind) {
  return kind == TaskKind::BoxAtLocation ? "box-at-location" : "water-in-box";
}

std::unique_ptr<Task> sample_task(TaskKind kind, const GoalRegions& r, const PourPoint& pour_point,
                                  const TaskLimits& limits, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (kind == TaskKind::BoxAtLocation) {
    const double x = r.x_min + (r.x_max - r.x_min) * unit(rng);
    const double z = r.z_min + (r.z_max - r.z_min) * unit(rng);
    return std::make_unique<BoxAtLocation>(x, z, limits);
  }
  return std::make_unique<WaterInBox>(r.share_min + (r.share_max - r.share_min) * unit(rng), pour_point, limits);
}

std::unique_ptr<Task> make_task(TaskKind kind, const std::vector<double>& goal, const PourPoint& pour_point,
                                const TaskLimits& limits) {
  if (kind == TaskKind::BoxAtLocation) {
    if (goal.size() != 2) throw std::invalid_argument("box-at-location needs a goal x,z");
    return std::make_unique<BoxAtLocation>(goal[0], goal[1], limits);
  }
  if (goal.size() != 1) throw std::invalid_argument("water-in-box needs a goal share V (e.g. 0.3)");
  if (!(goal[0] > 0 && goal[0] < 1)) throw std::invalid_argument("water-in-box: the share must be in (0, 1)");
  return std::make_unique<WaterInBox>(goal[0], pour_point, limits);
}

}  // namespace decant::planning
