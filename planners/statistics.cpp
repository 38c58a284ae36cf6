#include "planners/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/portable_random.hpp"

namespace decant::planning {

Interval wilson_interval(int k, int n, double z) {
  if (n <= 0) return {};
  if (k < 0 || k > n) throw std::invalid_argument("wilson_interval: k must lie in [0, n]");
  const double p = static_cast<double>(k) / n, z2 = z * z, denominator = 1 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  // At k = 0 and k = n the ends are exactly 0 and 1 (rounding would leave 1e-17 off).
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

double PairedCounts::difference() const {
  const int n = pairs();
  return n ? static_cast<double>(first_only - second_only) / n : kNaN;
}

Interval newcombe_paired_interval(const PairedCounts& c, double z) {
  const int n = c.pairs();
  if (n <= 0) return {};
  const int first = c.both + c.first_only, second = c.both + c.second_only;
  const double p1 = static_cast<double>(first) / n, p2 = static_cast<double>(second) / n;
  const Interval w1 = wilson_interval(first, n, z), w2 = wilson_interval(second, n, z);
  // phi of the 2x2 table; a positive association is shrunk by n/2 (Newcombe's correction).
  double association = static_cast<double>(c.both) * c.neither - static_cast<double>(c.first_only) * c.second_only;
  if (association > 0) association = std::max(0.0, association - n / 2.0);
  const double margins = static_cast<double>(first) * (n - first) * second * (n - second);
  const double phi = margins > 0 ? association / std::sqrt(margins) : 0.0;
  auto root = [&](double x, double y) { return std::sqrt(std::max(0.0, x * x - 2 * phi * x * y + y * y)); };
  const double d = p1 - p2;
  return {std::max(-1.0, d - root(p1 - w1.low, w2.high - p2)), std::min(1.0, d + root(w1.high - p1, p2 - w2.low))};
}

double mcnemar_exact_p(int b, int c) {
  if (b < 0 || c < 0) throw std::invalid_argument("mcnemar_exact_p: counts must not be negative");
  const int n = b + c, k = std::min(b, c);
  if (n == 0) return 1.0;
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in logs so large n stays finite.
  double tail = 0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2 * tail);
}

double mean_of(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1) * q;
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(values.size() - 1, below + 1);
  return values[below] + (h - static_cast<double>(below)) * (values[above] - values[below]);
}

Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples, std::uint64_t seed, double level) {
  if (values.empty() || resamples < 1) return {};
  portable::Engine rng(seed);  // its output sequence is fixed by the standard; no library distribution
  const std::uint64_t n = values.size();
  std::vector<double> means;
  means.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    double sum = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
      sum += values[static_cast<std::size_t>(rng() % n)];  // (the modulo bias is below n / 2^64)
    means.push_back(sum / static_cast<double>(values.size()));
  }
  const double tail = (1 - level) / 2;
  return {quantile(means, tail), quantile(means, 1 - tail)};
}

}  // namespace decant::planning
