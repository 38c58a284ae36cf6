// SDK tests: SplitMix64 (engine/plugin/decant_random.hpp), the seed mixer under the SDK's
// Random, the learned models' generator and the experiment's seed derivation, gives the
// reference generator's numbers (the first outputs of Vigna's splitmix64.c from state 0).
#include <gtest/gtest.h>

#include <cstdint>

#include "engine/plugin/decant_plugin.hpp"
#include "engine/plugin/decant_random.hpp"

namespace decant::sdk {
namespace {

TEST(SdkRandom, SplitMix64GivesTheReferenceSequence) {
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64_next(state), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64_next(state), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(splitmix64_next(state), 0x06C45D188009454Full);
  EXPECT_EQ(splitmix64_next(state), 0xF88BB8A8724C81ECull);
  EXPECT_EQ(state, 4 * kSplitMix64Increment);
}

TEST(SdkRandom, RandomFollowsSplitMix64AndStaysInItsInterval) {
  Random random(0);
  EXPECT_EQ(random.next(), 0xE220A8397B1DCDAFull);
  Random other(7);
  for (int i = 0; i < 1000; ++i) {
    const double u = other.uniform(-2.0, 3.0);
    EXPECT_GE(u, -2.0);
    EXPECT_LT(u, 3.0);
  }
}

}  // namespace
}  // namespace decant::sdk
