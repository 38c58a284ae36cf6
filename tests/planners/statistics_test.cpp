// The study's statistics against numbers worked out by hand from the closed formulas
// (Wilson's score interval; the binomial tail of McNemar's exact test; Newcombe's method
// 10 from the two Wilson intervals and the table's phi), and the bootstrap's properties.
#include <gtest/gtest.h>

#include <cmath>

#include "planners/statistics.hpp"

namespace decant::planning {
namespace {

TEST(Statistics, WilsonIntervalsOfKnownProportions) {
  // 8/10: centre (0.8 + z²/20) / (1 + z²/10), half-width z / (1 + z²/10) * sqrt(0.016 + z²/400).
  const Interval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.low, 0.490162471537, 1e-11);
  EXPECT_NEAR(a.high, 0.943317848546, 1e-11);
  const Interval none = wilson_interval(0, 10);  // [0, z² / (10 + z²)]
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.277532799863, 1e-11);
  const Interval b = wilson_interval(48, 50);
  EXPECT_NEAR(b.low, 0.865399093125, 1e-11);
  EXPECT_NEAR(b.high, 0.988961115672, 1e-11);
  EXPECT_DOUBLE_EQ(wilson_interval(10, 10).high, 1.0);
  EXPECT_NEAR(wilson_interval(10, 10).low, 1 - 0.277532799863, 1e-11);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).low));
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
}

TEST(Statistics, ExactMcNemarIsTheBinomialTailOfTheDiscordantPairs) {
  EXPECT_NEAR(mcnemar_exact_p(1, 7), 2.0 * (1 + 8) / 256, 1e-14);  // 0.0703125
  EXPECT_NEAR(mcnemar_exact_p(7, 1), 2.0 * (1 + 8) / 256, 1e-14);  // symmetric
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 2.0 / 32, 1e-14);             // 0.0625
  EXPECT_NEAR(mcnemar_exact_p(2, 10), 2.0 * (1 + 12 + 66) / 4096, 1e-14);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(3, 3), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);
  EXPECT_LT(mcnemar_exact_p(0, 200), 1e-50);  // large counts stay finite
}

TEST(Statistics, NewcombesPairedIntervalOfKnownTables) {
  // (both, first only, second only, neither) -> difference, low, high.
  struct Case {
    PairedCounts counts;
    double difference, low, high;
  };
  const Case cases[] = {
      {{36, 12, 2, 0}, 0.2, 0.056929584003, 0.340427602975},       // negative association: phi as is
      {{8, 5, 4, 27}, 1.0 / 44, -0.117032259788, 0.161612335421},  // positive: ad - bc shrunk by n/2
      {{50, 0, 0, 10}, 0.0, -0.051108147842, 0.051108147842},     {{3, 7, 1, 9}, 0.3, 0.024126771287, 0.520308469668},
      {{10, 0, 0, 0}, 0.0, -0.277532799863, 0.277532799863},  // no variation: phi = 0
  };
  for (const Case& c : cases) {
    EXPECT_NEAR(c.counts.difference(), c.difference, 1e-12);
    const Interval i = newcombe_paired_interval(c.counts);
    EXPECT_NEAR(i.low, c.low, 1e-11) << c.counts.both << " " << c.counts.first_only;
    EXPECT_NEAR(i.high, c.high, 1e-11) << c.counts.both << " " << c.counts.first_only;
  }
  EXPECT_TRUE(std::isnan(newcombe_paired_interval({}).low));
}

TEST(Statistics, TheBootstrapOverSeedsIsReproducibleAndCoversTheMean) {
  const std::vector<double> rates{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const Interval a = bootstrap_mean_interval(rates, 10000, 42), b = bootstrap_mean_interval(rates, 10000, 42);
  EXPECT_EQ(a.low, b.low);  // bit for bit: the same seed gives the same interval
  EXPECT_EQ(a.high, b.high);
  // The mean of 10 draws has sd sqrt(8.25 / 10) = 0.908: about 4.5 -+ 1.96 * 0.908.
  EXPECT_NEAR(a.low, 2.72, 0.15);
  EXPECT_NEAR(a.high, 6.28, 0.15);
  const Interval same = bootstrap_mean_interval({0.7, 0.7, 0.7}, 1000, 1);
  EXPECT_DOUBLE_EQ(same.low, 0.7);
  EXPECT_DOUBLE_EQ(same.high, 0.7);
  EXPECT_TRUE(std::isnan(bootstrap_mean_interval({}, 100, 1).low));
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(mean_of({1, 2, 6}), 3.0);
}

}  // namespace
}  // namespace decant::planning
