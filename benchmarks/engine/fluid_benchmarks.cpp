// Fluid step throughput: dam breaks of 10k to 1M particles on 1 and 2 threads (and one of
// them on both in alternation, for the speed-up), the PourWater scene, and the engine against
// the naive PBF of naive_pbf.hpp on the same scene in the same run — particle-steps per
// second with a per-stage breakdown. run_scaling.sh prints the scaling table.
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "benchmarks/engine/naive_pbf.hpp"
#include "engine/scene_builders.hpp"
#include "engine/simulation.hpp"

namespace {

using namespace decant;

// A simulation advanced `warmup` steps, kept per (scene, threads) so every benchmark
// repetition starts from the same moving state.
struct Prepared {
  std::unique_ptr<Simulation> sim;
  State start;
};

Prepared prepare(const SceneDef& scene, int threads, int warmup, SimdPath simd = best_simd_path()) {
  Prepared p{std::make_unique<Simulation>(scene, threads, simd), {}};
  for (int i = 0; i < warmup; ++i) p.sim->step();
  p.start = p.sim->state();
  p.sim->reset_profile();
  return p;
}

void report(benchmark::State& bm, const Simulation& sim, std::int64_t steps) {
  const double particles = static_cast<double>(sim.state().size());
  bm.counters["particles"] = particles;
  bm.counters["particle_steps_per_s"] =
      benchmark::Counter(particles * static_cast<double>(steps), benchmark::Counter::kIsRate);
  const StageProfile& p = sim.profile();
  const double per_step = p.steps ? 1.0 / static_cast<double>(p.steps) : 0.0;
  for (int s = 0; s < static_cast<int>(Stage::Count); ++s)
    bm.counters[std::string("ms_") + std::string(stage_name(static_cast<Stage>(s)))] = 1e3 * p.seconds[s] * per_step;
  bm.counters["embree_queries_per_step"] = static_cast<double>(p.collision_queries) * per_step;
  // Particles that lost neighbours to the list cap (0 in every scene here; nonzero would
  // mean the water is compressed far beyond rest density).
  bm.counters["neighbour_overflows_per_step"] = static_cast<double>(p.neighbour_overflows) * per_step;
  bm.SetLabel(std::string(simd_path_name(sim.simd_path())));
}

// Runs `steps_per_iteration` steps from the prepared state each iteration.
void run(benchmark::State& bm, Prepared& p, int steps_per_iteration) {
  std::int64_t steps = 0;
  for (auto _ : bm) {
    bm.PauseTiming();
    p.sim->set_state(p.start);
    bm.ResumeTiming();
    for (int i = 0; i < steps_per_iteration; ++i) p.sim->step();
    steps += steps_per_iteration;
  }
  report(bm, *p.sim, steps);
}

void BM_DamBreak(benchmark::State& bm) {
  const int particles = static_cast<int>(bm.range(0));
  const int threads = static_cast<int>(bm.range(1));
  static std::map<std::pair<int, int>, Prepared> cache;
  auto key = std::make_pair(particles, threads);
  if (!cache.count(key)) cache.emplace(key, prepare(scenes::dam_break(particles), threads, 40));
  run(bm, cache.at(key), particles >= 500000 ? 2 : 10);
}

// The same on the x86-64 baseline path (SSE2), for the ISA comparison.
void BM_DamBreakBaselineSimd(benchmark::State& bm) {
  static std::optional<Prepared> prepared;
  if (!prepared) prepared = prepare(scenes::dam_break(60000), 2, 40, SimdPath::Baseline);
  run(bm, *prepared, 10);
}

void BM_PourWater(benchmark::State& bm) {
  const int threads = static_cast<int>(bm.range(0));
  static std::map<int, Prepared> cache;
  if (!cache.count(threads)) cache.emplace(threads, prepare(scenes::pour_water_tall(), threads, 50));
  run(bm, cache.at(threads), 20);
}

// The engine and the naive PBF on one dam break (spacing 0.05 m, h = 0.1 m, 4 iterations,
// dt 5 ms), alternating batches of 10 steps from the same 40-step warm state so that both
// see the same machine load. The benchmark's time is the engine's; the naive solver's rate
// and the ratio are counters.
void BM_DamBreakAgainstNaivePbf(benchmark::State& bm) {
  const int particles = static_cast<int>(bm.range(0)), threads = static_cast<int>(bm.range(1));
  SolverSettings solver = scenes::throughput_solver();
  solver.particle_spacing = 0.05f;
  solver.smoothing_radius = 0.1f;
  Prepared engine = prepare(scenes::dam_break(particles, solver), threads, 40);
  bench::NaivePbf naive_start(engine.sim->model());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    for (int i = 0; i < 40; ++i) naive_start.step();
  });
  constexpr int kSteps = 10;
  double engine_seconds = 0, naive_seconds = 0;
  std::int64_t batches = 0;
  for (auto _ : bm) {
    engine.sim->set_state(engine.start);
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kSteps; ++i) engine.sim->step();
    const double e = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::optional<bench::NaivePbf> naive(naive_start);
    t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
      for (int i = 0; i < kSteps; ++i) naive->step();
    });
    naive_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const Vec3& p : naive->positions())
      if (!std::isfinite(p.x + p.y + p.z)) bm.SkipWithError("the naive PBF diverged");
    engine_seconds += e;
    ++batches;
    bm.SetIterationTime(e);
  }
  report(bm, *engine.sim, batches * kSteps);
  const double steps = static_cast<double>(batches * kSteps), n = static_cast<double>(particles);
  bm.counters["particle_steps_per_s"] = n * steps / engine_seconds;
  bm.counters["naive_particle_steps_per_s"] = n * steps / naive_seconds;
  bm.counters["speedup_over_naive"] = naive_seconds / engine_seconds;
}

// One dam break on 1 and on 2 threads, alternating batches of 10 steps from the same warm
// state so that both see the same machine load (on one SIMD path 1 and 2 threads compute
// bitwise the same steps). The benchmark's time is the 2-thread run's; the 1-thread rate and
// the speed-up are counters.
void BM_DamBreakThreadScaling(benchmark::State& bm) {
  const int particles = static_cast<int>(bm.range(0));
  Prepared two = prepare(scenes::dam_break(particles), 2, 40);
  Simulation one(scenes::dam_break(particles), 1);
  constexpr int kSteps = 10;
  double seconds[2] = {0, 0};  // 1 thread, 2 threads
  std::int64_t batches = 0;
  for (auto _ : bm) {
    double batch[2] = {0, 0};
    for (int t : {0, 1}) {
      Simulation& sim = t ? *two.sim : one;
      sim.set_state(two.start);
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < kSteps; ++i) sim.step();
      batch[t] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      seconds[t] += batch[t];
    }
    ++batches;
    bm.SetIterationTime(batch[1]);
  }
  report(bm, *two.sim, batches * kSteps);
  const double particle_steps = static_cast<double>(particles) * static_cast<double>(batches * kSteps);
  bm.counters["particle_steps_per_s"] = particle_steps / seconds[1];
  bm.counters["one_thread_particle_steps_per_s"] = particle_steps / seconds[0];
  bm.counters["two_thread_speedup"] = seconds[0] / seconds[1];
}

}  // namespace

BENCHMARK(BM_DamBreak)
    ->ArgNames({"particles", "threads"})
    ->ArgsProduct({{10000, 60000, 250000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DamBreakThreadScaling)
    ->ArgName("particles")
    ->Arg(60000)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(3);
BENCHMARK(BM_DamBreakBaselineSimd)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PourWater)->ArgName("threads")->DenseRange(1, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DamBreakAgainstNaivePbf)
    ->ArgNames({"particles", "threads"})
    ->Args({60000, 2})
    ->Args({60000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(5);

// The 1M-particle dam break only exists when the filter asks for it by name
// (--benchmark_filter=DamBreak1M): it needs a minute and about 1 GB.
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).find("DamBreak1M") != std::string::npos)
      benchmark::RegisterBenchmark("DamBreak1M", BM_DamBreak)
          ->ArgNames({"particles", "threads"})
          ->Args({1000000, 2})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Iterations(3);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
