#include "models/standardizer.hpp"

#include <cmath>
#include <limits>

namespace decant {

Standardizer::Standardizer(Eigen::Index columns)
    : mean_(Eigen::VectorXd::Zero(columns)), scale_(Eigen::VectorXd::Ones(columns)) {}

Standardizer Standardizer::fit(const RowMatrix& data) {
  Standardizer s(data.cols());
  if (data.rows() == 0) return s;
  s.mean_ = data.colwise().mean().transpose();
  for (Eigen::Index c = 0; c < data.cols(); ++c) {
    const double variance = (data.col(c).array() - s.mean_[c]).square().mean();
    const double scale = std::sqrt(variance);
    // As scikit-learn's _handle_zeros_in_scale: a (near-)constant column is only centred.
    s.scale_[c] = scale < 10 * std::numeric_limits<double>::epsilon() ? 1.0 : scale;
  }
  return s;
}

RowMatrix Standardizer::transform(const RowMatrix& data) const {
  return (data.rowwise() - mean_.transpose()).array().rowwise() / scale_.transpose().array();
}

void Standardizer::write(ByteWriter& out) const {
  out.u64(static_cast<std::uint64_t>(mean_.size()));
  out.f64_array(mean_.data(), mean_.size());
  out.f64_array(scale_.data(), scale_.size());
}

Standardizer Standardizer::read(ByteReader& in) {
  const std::size_t n = in.count("standardizer.columns", 2 * sizeof(double));
  Standardizer s;
  const std::vector<double> mean = in.f64_array("standardizer.mean", n);
  const std::vector<double> scale = in.f64_array("standardizer.scale", n);
  for (const double v : scale)
    if (!(v > 0)) in.fail("standardizer.scale", "scales must be positive");
  s.mean_ = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(n));
  s.scale_ = Eigen::Map<const Eigen::VectorXd>(scale.data(), static_cast<Eigen::Index>(n));
  return s;
}

}  // namespace decant
