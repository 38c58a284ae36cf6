#include "engine/pbf_kernels.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "engine/assert.hpp"

#define DECANT_SIMD_BODY "engine/pbf_kernels_simd.inl"
#include "engine/simd_variants.hpp"

namespace decant {

const PbfKernels& pbf_kernels(SimdPath path) {
#if DECANT_HAVE_X86_64_V3_PATH
  if (path == SimdPath::X86_64_V3) return simd_x86_64_v3::kernels;
#endif
  DECANT_ASSERT(path == SimdPath::Baseline, "the SIMD path is available in this build");
  return simd_baseline::kernels;
}

}  // namespace decant
