// Engine (internal): how a translation unit compiles its hot loops once per SIMD path. The
// loops live in a body file included twice, each time inside namespace
// DECANT_SIMD_NAMESPACE, the second time under `#pragma GCC target("arch=x86-64-v3")`:
//
//   #define DECANT_SIMD_BODY "engine/xyz_simd.inl"
//   #include "engine/simd_variants.hpp"
//
// gives decant::simd_baseline::... and (where available) decant::simd_x86_64_v3::....
// Only functions defined in the body get the target; headers are included beforehand, so
// no inline function shared with other translation units is compiled for AVX2. The body
// tests DECANT_SIMD_AVX2 (0 or 1), not __AVX2__: GCC does not redefine the ISA macros under
// a target pragma in C++.
#if !defined(DECANT_SIMD_BODY)
#error "define DECANT_SIMD_BODY before including engine/simd_variants.hpp"
#endif

#include "engine/simd_path.hpp"

#define DECANT_SIMD_NAMESPACE simd_baseline
#define DECANT_SIMD_AVX2 0
#include DECANT_SIMD_BODY
#undef DECANT_SIMD_AVX2
#undef DECANT_SIMD_NAMESPACE

#if DECANT_HAVE_X86_64_V3_PATH
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
#define DECANT_SIMD_NAMESPACE simd_x86_64_v3
#define DECANT_SIMD_AVX2 1
#include DECANT_SIMD_BODY
#undef DECANT_SIMD_AVX2
#undef DECANT_SIMD_NAMESPACE
#pragma GCC pop_options
#endif

#undef DECANT_SIMD_BODY
