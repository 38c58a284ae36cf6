// Physical facts of the PBF water in the shipped PourWater scene: it rests at rest
// density, is conserved, stays out of the walls when shaken, pours into the target, and
// is deterministic across runs and thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "benchmarks/scene_builders.hpp"
#include "engine/solver.hpp"
#include "tests/engine/test_support.hpp"

namespace decant {
namespace {

using testing::move_to;
using testing::settle;

// Every particle is finite, and the fractions add up to one.
void expect_conserved(const Simulation& sim, std::size_t count) {
  const State& s = sim.state();
  ASSERT_EQ(s.size(), count);
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_TRUE(std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && std::isfinite(s.z[i])) << "particle " << i;
    ASSERT_TRUE(std::isfinite(s.vx[i]) && std::isfinite(s.vy[i]) && std::isfinite(s.vz[i])) << "particle " << i;
  }
  const Measurement m = sim.measure();
  double total = m.spilled;
  for (double f : m.fraction_in) total += f;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(Hydrostatic, AFilledGlassSettlesAtRestDensity) {
  Simulation sim(scenes::pour_water_tall(), 2);
  const std::size_t n = sim.state().size();
  settle(sim, 200);  // 2 s
  const State& s = sim.state();
  const std::vector<float> rho = compute_densities(sim.model(), s);
  const float rho0 = sim.model().rest_density(), h = sim.model().kernels().h;
  const float surface = *std::max_element(s.z.begin(), s.z.end());
  double sum = 0, worst = 0, speed = 0;
  int interior = 0;
  for (std::size_t i = 0; i < n; ++i) {
    speed += length(s.velocity(i));
    if (s.z[i] > surface - h) continue;  // the free surface is under-dense by nature
    const double error = std::abs(rho[i] / rho0 - 1.0);
    sum += error;
    worst = std::max(worst, error);
    ++interior;
  }
  ASSERT_GT(interior, static_cast<int>(n) / 2);
  EXPECT_LT(sum / interior, 0.01) << "mean density error";
  EXPECT_LT(worst, 0.03) << "largest density error";
  EXPECT_LT(speed / n, 0.02) << "mean speed, m/s";
  EXPECT_DOUBLE_EQ(sim.measure().fraction_in[0], 1.0);
  expect_conserved(sim, n);
}

// Counts particles inside any wall solid, in each container's own frame.
int particles_in_walls(const Simulation& sim) {
  int count = 0;
  const State& s = sim.state();
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t c = 0; c < sim.model().containers().size(); ++c)
      count += sim.model().containers()[c].inside_solid(s.container_poses[c].to_local(s.position(i)));
  return count;
}

TEST(Containment, ShakingAndRotatingAtTheSpeedLimitsLeavesNoParticleInOrThroughAWall) {
  Simulation sim(scenes::pour_water_tall(), 2);
  const std::size_t n = sim.state().size();
  const int ci = sim.model().controllable_index();
  const ContainerGeometry& pourer = sim.model().containers()[ci];
  settle(sim, 30);
  ASSERT_TRUE(move_to(sim, 0.0f, 0.40f, 0.0f, 0.5f, 0.0f));

  // Per particle: inside the cavity (1), outside the outer box below the rim (2), else 0.
  auto classify = [&](std::vector<int>& out) {
    const State& s = sim.state();
    out.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 l = s.container_poses[ci].to_local(s.position(i));
      if (pourer.inner_box().contains(l)) out[s.id[i]] = 1;
      else if (!pourer.outer_box().contains(l) && l.z < pourer.inner_size().z) out[s.id[i]] = 2;
    }
  };
  std::vector<int> before, after;
  classify(before);
  const float v = sim.model().max_step_translation(), w = sim.model().max_step_rotation();
  int in_walls = 0, through_walls = 0, rejected = 0;
  for (int k = 0; k < 500; ++k) {  // 5 s: five patterns of full-speed back-and-forth
    const float sign = (k / 12) % 2 ? -1.0f : 1.0f;
    PoseIncrement inc;
    switch (k / 100) {
      case 0: inc = {sign * v, 0, 0}; break;
      case 1: inc = {0, sign * v, 0}; break;
      case 2: inc = {0, 0, sign * w}; break;
      case 3: inc = {sign * v * 0.7071f, sign * v * 0.7071f, -sign * w}; break;
      default: inc = {-sign * v, 0, sign * w}; break;
    }
    if (!sim.step(inc)) ++rejected;
    in_walls += particles_in_walls(sim);
    classify(after);
    for (std::size_t i = 0; i < n; ++i) through_walls += before[i] == 1 && after[i] == 2;
    before.swap(after);
  }
  EXPECT_EQ(in_walls, 0);
  EXPECT_EQ(through_walls, 0);
  EXPECT_EQ(rejected, 0) << "the pattern should stay clear of the target and the floor";
  EXPECT_GT(sim.profile().collision_queries, 0) << "the walls were never touched: the test tests nothing";
  expect_conserved(sim, n);
}

TEST(Pouring, TiltingBesideTheTargetPoursMostWaterInAndTheTargetHoldsIt) {
  Simulation sim(scenes::pour_water_tall(), 2);
  const std::size_t n = sim.state().size();
  const int target = sim.model().target_index();
  settle(sim, 30);
  ASSERT_TRUE(move_to(sim, 0.0f, 0.45f, 0.0f, 0.5f, 0.0f));
  ASSERT_TRUE(move_to(sim, 0.25f, 0.45f, 0.0f, 0.5f, 0.0f));
  EXPECT_DOUBLE_EQ(sim.measure().spilled, 0.0) << "a moderate move spilled";
  ASSERT_TRUE(move_to(sim, 0.25f, 0.45f, 2.0f, 0.5f, 2.0f));
  settle(sim, 100);
  ASSERT_TRUE(move_to(sim, 0.25f, 0.45f, 0.0f, 0.5f, 2.0f));
  settle(sim, 50);
  const double poured = sim.measure().fraction_in[target];
  EXPECT_GT(poured, 0.5);
  expect_conserved(sim, n);
  EXPECT_EQ(particles_in_walls(sim), 0);
  settle(sim, 200);  // the target holds its water for 2 s
  EXPECT_GE(sim.measure().fraction_in[target], poured - 0.002) << "the target leaks";
}

TEST(Determinism, SameSceneTwiceAndOneVersusTwoThreadsAreBitwiseEqual) {
  auto run = [](int threads) {
    Simulation sim(scenes::pour_water_tall(), threads);
    for (int k = 0; k < 60; ++k) sim.step({0.004f, 0.006f, k > 30 ? 0.02f : 0.0f});
    return state_hash(sim.state());
  };
  const std::uint64_t first = run(2);
  EXPECT_EQ(first, run(2));
  EXPECT_EQ(first, run(1));
}

TEST(Determinism, DamBreakHashDoesNotDependOnThreads) {
  auto run = [](int threads) {
    Simulation sim(scenes::dam_break(4000), threads);
    settle(sim, 40);
    return state_hash(sim.state());
  };
  EXPECT_EQ(run(1), run(2));
}

TEST(Moves, ARejectedMoveHoldsThePose) {
  Simulation sim(scenes::pour_water_tall(), 2);
  const int ci = sim.model().controllable_index();
  const Pose before = sim.state().container_poses[ci];
  EXPECT_FALSE(sim.step({0.0f, -0.01f, 0.0f}));  // into the floor
  EXPECT_EQ(sim.state().container_poses[ci].z, before.z);
  EXPECT_TRUE(sim.step({0.0f, 0.01f, 0.0f}));
  EXPECT_NEAR(sim.state().container_poses[ci].z, before.z + 0.01f, 1e-6f);
  EXPECT_THROW(sim.check_increment({0.02f, 0.0f, 0.0f}), std::invalid_argument);
  EXPECT_THROW(sim.check_increment({0.0f, 0.0f, 0.05f}), std::invalid_argument);
  EXPECT_NO_THROW(sim.check_increment({0.007f, 0.007f, 0.03f}));
}

}  // namespace
}  // namespace decant
