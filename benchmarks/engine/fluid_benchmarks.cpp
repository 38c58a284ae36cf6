// Fluid step throughput: dam breaks of 10k to 1M particles on 1 and 2 threads, and the
// PourWater scene, as particle-steps per second with a per-stage breakdown.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "benchmarks/scene_builders.hpp"
#include "engine/simulation.hpp"

namespace {

using namespace decant;

// A simulation advanced `warmup` steps, kept per (scene, threads) so every benchmark
// repetition starts from the same moving state.
struct Prepared {
  std::unique_ptr<Simulation> sim;
  State start;
};

Prepared prepare(const SceneDef& scene, int threads, int warmup) {
  Prepared p{std::make_unique<Simulation>(scene, threads), {}};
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
  for (int s = 0; s < static_cast<int>(Stage::Count); ++s)
    bm.counters[std::string("ms_") + std::string(stage_name(static_cast<Stage>(s)))] =
        p.steps ? 1e3 * p.seconds[s] / static_cast<double>(p.steps) : 0.0;
  bm.counters["embree_queries_per_step"] =
      p.steps ? static_cast<double>(p.collision_queries) / static_cast<double>(p.steps) : 0.0;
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

void BM_PourWater(benchmark::State& bm) {
  const int threads = static_cast<int>(bm.range(0));
  static std::map<int, Prepared> cache;
  if (!cache.count(threads)) cache.emplace(threads, prepare(scenes::pour_water_tall(), threads, 50));
  run(bm, cache.at(threads), 20);
}

}  // namespace

BENCHMARK(BM_DamBreak)
    ->ArgNames({"particles", "threads"})
    ->ArgsProduct({{10000, 60000, 250000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PourWater)->ArgName("threads")->DenseRange(1, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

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
