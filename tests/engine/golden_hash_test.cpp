// Golden hashes (tests/README.md): the final state of two fixed runs, hashed bitwise, must
// equal the value stored here for this build's compiler, build type and SIMD path, on one
// and on two threads. A change to the physics that stays inside every other test's
// tolerance still changes these bits: such a change updates the values in the same commit,
// with a line in the commit message saying why (the procedure is in tests/README.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/scene_builders.hpp"
#include "tests/engine/test_support.hpp"

namespace decant {
namespace {

// The dam break of the 1-versus-2-thread test (cohesion on, so every kernel branch runs),
// 40 steps; the PourWater pour: the pourer moves and tilts for 60 steps.
State golden_dam_break(int threads, SimdPath simd) {
  SolverSettings solver = scenes::throughput_solver();
  solver.cohesion = 0.1f;
  Simulation sim(scenes::dam_break(4000, solver), threads, simd);
  testing::settle(sim, 40);
  return sim.state();
}

State golden_pour(int threads, SimdPath simd) {
  Simulation sim(scenes::pour_water_tall(), threads, simd);
  for (int k = 0; k < 60; ++k) sim.step({0.004f, 0.006f, k > 30 ? 0.02f : 0.0f});
  return sim.state();
}

struct Golden {
  const char* build;  // DECANT_GOLDEN_BUILD: compiler, build type, sanitizer
  SimdPath simd;
  std::uint64_t dam_break, pour;
};

// The stored values, one per build of .ci/run and SIMD path (the builds do not share bits:
// tests/README.md says why). Update them only with a deliberate change to the physics.
constexpr Golden kGolden[] = {
    {"gcc-12 Release", SimdPath::Baseline, 0x39a8c7d09336f515, 0xde633f42bb0a5845},
    {"gcc-12 Release", SimdPath::X86_64_V3, 0x029e81da2d80f871, 0x2924cbe995b6188c},
    {"gcc-12 RelWithDebInfo asan+ubsan", SimdPath::Baseline, 0x59d9c03a90e5d84e, 0xb8ecdbb4d094303d},
    {"gcc-12 RelWithDebInfo asan+ubsan", SimdPath::X86_64_V3, 0xf753c29b7523312d, 0xc05678d70e763f37},
    {"gcc-12 RelWithDebInfo tsan", SimdPath::Baseline, 0xd9609f8ec2833f5c, 0x4508e63e7ad4d04a},
    {"gcc-12 RelWithDebInfo tsan", SimdPath::X86_64_V3, 0xba61b9a4b1b9b0aa, 0x2cd3b45df5eade38},
};

const Golden* stored(SimdPath simd) {
  for (const Golden& g : kGolden)
    if (g.build == std::string(DECANT_GOLDEN_BUILD) && g.simd == simd) return &g;
  return nullptr;
}

// Named so that the ThreadSanitizer step (tests/tsan/run_tsan_tests.sh) runs it too.
TEST(Determinism, EachSimdPathGivesItsStoredGoldenHashes) {
  int checked = 0;
  for (SimdPath simd : {SimdPath::Baseline, SimdPath::X86_64_V3}) {
    if (!simd_path_supported(simd)) continue;
    const std::uint64_t dam = state_hash(golden_dam_break(1, simd)), pour = state_hash(golden_pour(1, simd));
    std::printf("%s, %s: dam break 0x%016llx, pour 0x%016llx\n", DECANT_GOLDEN_BUILD,
                std::string(simd_path_name(simd)).c_str(), static_cast<unsigned long long>(dam),
                static_cast<unsigned long long>(pour));
    EXPECT_EQ(state_hash(golden_dam_break(2, simd)), dam) << simd_path_name(simd) << ": 2 threads differ from 1";
    EXPECT_EQ(state_hash(golden_pour(2, simd)), pour) << simd_path_name(simd) << ": 2 threads differ from 1";
    const Golden* g = stored(simd);
    if (!g) continue;
    EXPECT_EQ(dam, g->dam_break) << DECANT_GOLDEN_BUILD << ", " << simd_path_name(simd)
                                 << ": the dam break's final state changed (tests/README.md: golden hashes)";
    EXPECT_EQ(pour, g->pour) << DECANT_GOLDEN_BUILD << ", " << simd_path_name(simd)
                             << ": the pour's final state changed (tests/README.md: golden hashes)";
    ++checked;
  }
  if (checked == 0) GTEST_SKIP() << "no stored golden hashes for '" << DECANT_GOLDEN_BUILD << "' on this CPU's paths";
}

}  // namespace
}  // namespace decant
