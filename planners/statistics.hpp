// Planning: the statistics of the study: intervals for rates pooled over seeds, for the
// mean of per-seed rates, and for the paired difference of two planners on the same goals.
//
// - Wilson score interval for a pooled proportion k/n: good coverage down to small n and
//   rates near 0 or 1 (unlike the Wald interval), and never outside [0, 1].
// - Paired difference of proportions on the same goals: Newcombe's (1998) method 10, the
//   hybrid score interval that joins the two Wilson intervals through the phi correlation
//   of the pairs (with Newcombe's continuity-corrected phi for a positive association). It
//   uses the pairing, keeps the Wilson interval's behaviour at 0 and 1 and needs no
//   resampling. Its test companion is the exact McNemar test.
// - Both treat every goal as an independent pair. Goals of one seed share that seed's
//   fitted models, so the study also reports the mean of per-seed rates with a percentile
//   bootstrap over seeds (a cluster bootstrap): it carries the model-to-model variation.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace decant::planning {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Interval {
  double low = kNaN, high = kNaN;
};

inline constexpr double kZ95 = 1.959963984540054;  // the standard normal's 97.5% quantile

// The Wilson score interval for k successes in n trials (NaN when n = 0).
Interval wilson_interval(int k, int n, double z = kZ95);

// Two binary outcomes on each of n pairs (first: "ours", second: "control").
struct PairedCounts {
  int both = 0;         // a: both succeed
  int first_only = 0;   // b
  int second_only = 0;  // c
  int neither = 0;      // d
  int pairs() const { return both + first_only + second_only + neither; }
  // The first's rate minus the second's: (b - c) / n (NaN when there are no pairs).
  double difference() const;
};

// Newcombe's method 10 for the difference of the paired proportions (NaN without pairs).
Interval newcombe_paired_interval(const PairedCounts& counts, double z = kZ95);

// The exact McNemar test: the two-sided binomial test of b successes in b + c discordant
// pairs at p = 1/2, p = min(1, 2 P(X <= min(b, c))); 1 without discordant pairs.
double mcnemar_exact_p(int first_only, int second_only);

// The percentile bootstrap interval of the mean of `values` (e.g. one rate per seed):
// `resamples` means of as many values drawn with replacement, by a generator seeded with
// `seed` (the same numbers on every platform). NaN when `values` is empty.
Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples, std::uint64_t seed,
                                 double level = 0.95);

// The mean, and the type-7 quantile (linear interpolation between order statistics).
double mean_of(const std::vector<double>& values);
double quantile(std::vector<double> values, double q);

}  // namespace decant::planning
