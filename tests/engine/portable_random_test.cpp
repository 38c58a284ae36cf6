// The result-deciding draws (common/portable_random.hpp): pinned values that hold with any
// standard library, and, with libstdc++, the same numbers as its own distributions (which
// every earlier release used), so that no seed's jitter, goal, split or interval moved.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "common/portable_random.hpp"
#include "planners/statistics.hpp"

namespace decant {
namespace {

TEST(PortableRandom, PinnedDraws) {
  portable::Engine jitter(42);
  EXPECT_EQ(portable::uniform(jitter, -0.001f, 0.001f), 0x1.0b8cc8p-11f);
  EXPECT_EQ(portable::uniform(jitter, -0.001f, 0.001f), 0x1.2391fp-12f);
  EXPECT_EQ(portable::uniform(jitter, -0.001f, 0.001f), 0x1.0864b4p-11f);
  portable::Engine goal(7);
  EXPECT_EQ(portable::unit_double(goal()), 0x1.823eca63d6cdbp-1);
  EXPECT_EQ(portable::unit_double(goal()), 0x1.e60acea8f4698p-1);
  EXPECT_EQ(portable::unit_double(goal()), 0x1.e0edcc1206968p-4);
  for (const auto& [n, expected] : {std::pair<int, std::vector<int>>{10, {8, 4, 2, 0, 6, 9, 3, 7, 1, 5}},
                                    std::pair<int, std::vector<int>>{7, {4, 6, 5, 3, 2, 1, 0}}}) {
    std::vector<int> v(static_cast<std::size_t>(n));
    std::iota(v.begin(), v.end(), 0);
    portable::Engine split(11);
    portable::shuffle(v.begin(), v.end(), split);
    EXPECT_EQ(v, expected) << n << " elements";
  }
  // The 10000th output of mt19937_64, fixed by the standard.
  portable::Engine engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
}

TEST(PortableRandom, TheUnitIntervalExcludesOne) {
  EXPECT_EQ(portable::unit_double(~0ull), std::nextafter(1.0, 0.0));
  EXPECT_EQ(portable::unit_float(~0ull), std::nextafter(1.0f, 0.0f));
  EXPECT_EQ(portable::unit_double(0), 0.0);
  EXPECT_EQ(portable::unit_double(1ull << 63), 0.5);
}

TEST(PortableRandom, TheBootstrapIntervalIsPinned) {
  const std::vector<double> values{0.1, 0.4, 0.35, 0.8, 0.5, 0.2};
  const planning::Interval i = planning::bootstrap_mean_interval(values, 200, 3);
  EXPECT_EQ(i.low, 0.20833333333333334);  // the values the previous code gave
  EXPECT_EQ(i.high, 0.58354166666666674);
}

#if defined(__GLIBCXX__)
// What the previous releases computed, compared draw by draw over many seeds and ranges.
TEST(PortableRandom, ReproducesLibstdcxxBitForBit) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    std::mt19937_64 theirs(seed);
    portable::Engine ours(seed);
    const float a = 0.0005f * static_cast<float>(seed % 7 + 1);
    std::uniform_real_distribution<float> jitter(-a, a);
    std::uniform_real_distribution<double> unit(0.0, 1.0), wide(-3.5, 12.25);
    for (int k = 0; k < 300; ++k) {
      ASSERT_EQ(portable::uniform(ours, -a, a), jitter(theirs)) << "seed " << seed << " draw " << k;
      ASSERT_EQ(portable::unit_double(ours()), unit(theirs)) << "seed " << seed << " draw " << k;
      ASSERT_EQ(portable::uniform(ours, -3.5, 12.25), wide(theirs)) << "seed " << seed << " draw " << k;
    }
    for (std::size_t n : {0, 1, 2, 3, 4, 5, 17, 64, 101, 1000}) {
      std::vector<std::size_t> x(n), y(n);
      std::iota(x.begin(), x.end(), 0);
      std::iota(y.begin(), y.end(), 0);
      std::shuffle(x.begin(), x.end(), theirs);
      portable::shuffle(y.begin(), y.end(), ours);
      ASSERT_EQ(x, y) << "seed " << seed << ", " << n << " elements";
    }
    for (std::uint64_t range : {1ull, 2ull, 3ull, 1000ull, (1ull << 63) + 5, ~0ull}) {
      std::uniform_int_distribution<std::uint64_t> d(0, range - 1);
      ASSERT_EQ(portable::below(ours, range), d(theirs)) << "seed " << seed << ", range " << range;
    }
    ASSERT_EQ(ours(), theirs()) << "the two engines must have drawn as often";
  }
}
#endif

}  // namespace
}  // namespace decant
