// Learned models: box-constrained minimisation with L-BFGS-B (LBFGS++), keeping the best
// point ever evaluated, so a failed line search still returns a usable optimum.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

namespace decant {

// f(x, gradient) returns the objective at x and writes its gradient.
using Objective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& gradient)>;

struct MinimizerResult {
  Eigen::VectorXd x;
  double value = 0;
  int evaluations = 0;
  std::string stopped_early;  // empty when the solver converged; else the solver's complaint
};

// Tolerances as scipy's L-BFGS-B defaults (scikit-learn's optimiser): projected gradient
// 1e-5, relative decrease 2.2e-9, 10 corrections, 15000 iterations.
MinimizerResult minimize_with_bounds(const Objective& f, Eigen::VectorXd start, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper);

}  // namespace decant
