// Stepping in C++ two ways, alternated in one process: Simulation::step() once per step
// (one task_arena::execute per step: what `decant simulate`, sim.step() and sim.step(n) of
// the Python module do) against all steps inside one execute (decant::step directly). Each
// round restores the same start state, so both ways do the same work. Prints one line per
// round: ms per step of each way and the median of the single steps of the first way (a
// step's own cost, without the preemptions a loaded machine adds to the mean).
//
//   step_calls SCENE [--threads T] [--steps N] [--rounds R] [--from-state FILE]
//
// benchmarks/python/step_overhead.py runs it beside the Python module and `decant simulate`.
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/input_limits.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "engine/snapshot.hpp"

namespace {

using namespace decant;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options {
  std::string scene, from_state;
  int threads = 2, steps = 200, rounds = 5;
};

constexpr const char* kUsage =
    "usage: step_calls SCENE [--threads T] [--steps N] [--rounds R] [--from-state FILE]\n"
    "  T threads (default 2), N steps per way and round (default 200), R rounds (default 5);\n"
    "  FILE a snapshot of `decant simulate --save-state` to start from (default: the scene's initial state)\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "step_calls: %s\n%s", why.c_str(), kUsage);
  return 2;
}

bool parse_count(const char* text, long high, int* out) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 1 || v > high) return false;
  *out = static_cast<int>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--help" || arg == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else if (arg == "--from-state" && has_value) {
      o.from_state = argv[++i];
    } else if ((arg == "--threads" || arg == "--steps" || arg == "--rounds") && has_value) {
      int* field = arg == "--threads" ? &o.threads : arg == "--steps" ? &o.steps : &o.rounds;
      const long high = arg == "--threads" ? limits::kThreads : 1'000'000;
      if (!parse_count(argv[++i], high, field))
        return usage(arg + ": expected a whole number from 1 to " + std::to_string(high));
    } else if (arg[0] != '-' && o.scene.empty()) {
      o.scene = arg;
    } else {
      return usage("unexpected argument " + arg);
    }
  }
  if (o.scene.empty()) return usage("no SCENE given");

  try {
    Simulation sim(load_scene_file(o.scene), o.threads);
    const State start = o.from_state.empty() ? sim.state() : load_snapshot(o.from_state, sim.model());
    WorkspacePtr workspace = make_workspace(sim.model());
    State state = start;
    tbb::task_arena arena(o.threads);
    // Warm-up: both workspaces sized, the arena's worker threads created.
    sim.set_state(start);
    for (int k = 0; k < 10; ++k) sim.step();
    arena.execute([&] {
      for (int k = 0; k < 10; ++k) step(sim.model(), state, *workspace, {});
    });

    std::printf("%s, %zu particles, %d threads, %d steps per way and round\n", o.scene.c_str(), start.size(), o.threads,
                o.steps);
    std::printf("round  per_call_ms  one_execute_ms  per_call_median_single_step_ms\n");
    std::vector<double> single(static_cast<std::size_t>(o.steps));
    for (int r = 0; r < o.rounds; ++r) {
      sim.set_state(start);
      const Clock::time_point t0 = Clock::now();
      for (int k = 0; k < o.steps; ++k) {
        const Clock::time_point s = Clock::now();
        sim.step();
        single[static_cast<std::size_t>(k)] = seconds_since(s);
      }
      const double per_call = seconds_since(t0) / o.steps;

      state = start;
      const Clock::time_point t1 = Clock::now();
      arena.execute([&] {
        for (int k = 0; k < o.steps; ++k) step(sim.model(), state, *workspace, {});
      });
      const double one_execute = seconds_since(t1) / o.steps;
      if (state.x != sim.state().x || state.z != sim.state().z || state.step != sim.state().step)
        throw std::logic_error("the two ways ended in different states");
      std::printf("%5d  %11.4f  %14.4f  %30.4f\n", r + 1, 1e3 * per_call, 1e3 * one_execute, 1e3 * median(single));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_calls: %s\n", e.what());
    const bool bad_input = dynamic_cast<const SceneError*>(&e) || dynamic_cast<const SnapshotError*>(&e) ||
                           dynamic_cast<const InputFileError*>(&e);
    return bad_input ? 2 : 1;
  }
}
