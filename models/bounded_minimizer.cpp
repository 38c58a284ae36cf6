#include "models/bounded_minimizer.hpp"

#include <LBFGSB.h>

#include <cmath>
#include <limits>

namespace decant {

MinimizerResult minimize_with_bounds(const Objective& f, Eigen::VectorXd start, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper) {
  MinimizerResult best;
  best.value = std::numeric_limits<double>::infinity();
  best.x = start.cwiseMax(lower).cwiseMin(upper);
  auto tracked = [&](const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
    ++best.evaluations;
    double value = std::numeric_limits<double>::infinity();
    if (x.allFinite()) value = f(x, gradient);
    if (!std::isfinite(value)) gradient.setZero();
    if (value < best.value) {
      best.value = value;
      best.x = x;
    }
    return value;
  };

  LBFGSpp::LBFGSBParam<double> param;
  param.m = 10;
  param.epsilon = 1e-5;
  param.epsilon_rel = 0;
  param.past = 1;
  param.delta = 1e7 * std::numeric_limits<double>::epsilon();
  param.max_iterations = 15000;
  LBFGSpp::LBFGSBSolver<double> solver(param);
  Eigen::VectorXd x = best.x;
  double value = 0;
  try {
    solver.minimize(tracked, x, value, lower, upper);
  } catch (const std::exception& e) {
    // LBFGS++ throws when its line search cannot make progress; the best point stands.
    best.stopped_early = e.what();
  }
  return best;
}

}  // namespace decant
