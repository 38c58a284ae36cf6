// Engine: the instruction-set path the solver's hot loops run on. They are compiled once
// for the x86-64 baseline (SSE2) and once for x86-64-v3 (AVX2, FMA); each Workspace runs
// one path, by default the widest the CPU supports. See the README's "Determinism".
#pragma once

#include <string_view>

// The x86-64-v3 path needs GCC's per-function target pragmas on x86-64.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define DECANT_HAVE_X86_64_V3_PATH 1
#else
#define DECANT_HAVE_X86_64_V3_PATH 0
#endif

namespace decant {

enum class SimdPath { Baseline, X86_64_V3 };

// Whether this build has the path and this CPU can run it.
bool simd_path_supported(SimdPath path);
SimdPath best_simd_path();
std::string_view simd_path_name(SimdPath path);  // "baseline", "x86-64-v3"

}  // namespace decant
