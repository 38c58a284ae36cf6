// Engine: choosing the SIMD path a process runs (engine/simd_path.hpp). The two paths give
// different bits (README: Determinism), so a run records its path and may pin one:
// `--simd auto|baseline|x86-64-v3` on the command line pins it for the whole process, and
// best_simd_path() (every Simulation's default, and the renderer's) then returns it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/simd_path.hpp"

namespace decant {

// "auto" (std::nullopt: the best path this CPU supports), "baseline" or "x86-64-v3".
// Throws std::invalid_argument naming `what` and the accepted values.
std::optional<SimdPath> parse_simd_choice(std::string_view text, const std::string& what = "--simd");

// Pins the process's path; throws std::invalid_argument (naming the CPU and the flag) when
// this build or CPU cannot run it, unless `check` is false (under MPI, where the ranks
// check it together and name the rank that cannot). Call it before any Simulation is made
// (a Simulation refuses a path its CPU cannot run).
void pin_simd_path(SimdPath path, bool check = true);
bool simd_path_pinned();
// "x86-64-v3 (pinned by --simd)" or "x86-64-v3 (auto: the best this CPU supports)".
std::string simd_path_description();

// The paths this build and CPU can run, baseline first. The environment variable
// DECANT_SIMD_LIMIT=baseline hides x86-64-v3 (as on an older CPU: for tests, and to make
// one node of a cluster behave like the oldest).
std::vector<SimdPath> supported_simd_paths();
// The paths compiled into this build ("baseline, x86-64-v3").
std::string compiled_simd_paths();

// The CPU's model name (/proc/cpuinfo), or "an unknown CPU".
std::string cpu_model_name();

}  // namespace decant
