#include "engine/simd_path.hpp"

namespace decant {

bool simd_path_supported(SimdPath path) {
  switch (path) {
    case SimdPath::Baseline: return true;
    case SimdPath::X86_64_V3:
#if DECANT_HAVE_X86_64_V3_PATH
      __builtin_cpu_init();  // idempotent; needed if called before the constructors ran
      return __builtin_cpu_supports("x86-64-v3");
#else
      return false;
#endif
  }
  return false;
}

SimdPath best_simd_path() {
  return simd_path_supported(SimdPath::X86_64_V3) ? SimdPath::X86_64_V3 : SimdPath::Baseline;
}

std::string_view simd_path_name(SimdPath path) {
  return path == SimdPath::X86_64_V3 ? "x86-64-v3" : "baseline";
}

}  // namespace decant
