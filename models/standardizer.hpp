// Learned models: per-column standardisation (x - mean) / std with scikit-learn's
// StandardScaler semantics (population std; a constant column keeps scale 1).
#pragma once

#include <Eigen/Core>

#include "models/model_file.hpp"

namespace decant {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Standardizer {
 public:
  Standardizer() = default;
  // The identity transform over `columns` columns.
  explicit Standardizer(Eigen::Index columns);
  // Means and population standard deviations of each column of `data` (rows = samples).
  static Standardizer fit(const RowMatrix& data);

  RowMatrix transform(const RowMatrix& data) const;

  Eigen::Index columns() const { return mean_.size(); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& scale() const { return scale_; }

  void write(ByteWriter& out) const;
  static Standardizer read(ByteReader& in);

 private:
  Eigen::VectorXd mean_, scale_;
};

}  // namespace decant
