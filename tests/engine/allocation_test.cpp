// The solver reuses its buffers: a step allocates no memory once the workspace has seen the
// particle count and the extent of the water (its grid grows, geometrically, when the water
// spreads over more cells than before). This binary counts every operator new of the
// process (its own binary: the replacement is global).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "engine/scene_builders.hpp"
#include "tests/engine/test_support.hpp"

namespace {
std::atomic<long long> allocations{0};
}  // namespace

// Not inlined: GCC would otherwise see free() of a pointer from `new` where a replaced
// delete is inlined into its caller, and warn of a mismatched pair (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace decant {
namespace {

TEST(Allocation, StepsOverWaterTheWorkspaceHasSeenAllocateNothing) {
  Simulation sim(scenes::pour_water_tall(), 2);
  testing::settle(sim, 20);
  ASSERT_TRUE(testing::move_to(sim, 0.0f, 0.35f, 0.3f, 0.5f, 1.0f));  // moving walls, a rotated pourer
  const State start = sim.state();
  auto shake = [&] {
    for (int k = 0; k < 20; ++k) sim.step({k < 10 ? 0.004f : -0.004f, 0.0f, k < 10 ? 0.02f : -0.02f});
  };
  shake();
  sim.set_state(start);  // same sizes: a copy into the existing buffers
  const long long before = allocations.load();
  shake();
  EXPECT_EQ(allocations.load() - before, 0) << "operator new calls in 20 steps";

  const long long probe = allocations.load();
  int* volatile p = new int(1);  // the counter works
  delete p;
  EXPECT_EQ(allocations.load() - probe, 1);
}

}  // namespace
}  // namespace decant
