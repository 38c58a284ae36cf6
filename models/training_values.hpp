// Learned models: the values a model can be fitted on. Both fits sum squares of their
// training values (variances, the forest's split criterion), which overflow double
// precision long before the values themselves do, and the forest compares its inputs in
// single precision (as scikit-learn does), so training data are checked before any work.
#pragma once

#include <Eigen/Core>
#include <cfloat>
#include <stdexcept>
#include <string>

#include "models/standardizer.hpp"

namespace decant {

// The largest magnitude of any training value: squares of sums of up to 10^50 such
// values stay finite, so no fit overflows on data within it.
inline constexpr double kLargestTrainingValue = 1e100;
// The forest's inputs must also fit single precision (scikit-learn refuses larger ones too).
inline constexpr double kLargestForestInput = FLT_MAX;

// A training value a model cannot be fitted on. It keeps the value's place (row and
// column of the inputs or of the outputs, from 0) so that callers can name the column.
class TrainingValueError : public std::invalid_argument {
 public:
  TrainingValueError(const std::string& model, bool in_outputs, Eigen::Index row, Eigen::Index column,
                     std::string reason);
  bool in_outputs() const { return in_outputs_; }
  Eigen::Index row() const { return row_; }
  Eigen::Index column() const { return column_; }
  // What is wrong with the value, without its place, e.g. "1e+300 is larger than ...".
  const std::string& reason() const { return reason_; }

 private:
  bool in_outputs_;
  Eigen::Index row_, column_;
  std::string reason_;
};

// Throws TrainingValueError for the first value (row by row) that is not finite or is
// larger than `limit` in magnitude; `limit_meaning` says why the limit exists.
void check_training_values(const RowMatrix& values, bool outputs, double limit, const char* limit_meaning,
                           const std::string& model);

}  // namespace decant
