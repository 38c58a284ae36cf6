// Engine (internal): the PBF kernels — per-particle gathers over the neighbour lists for
// the density constraint, the position correction, vorticity and velocity. The only
// translation unit compiled with -ffast-math; one copy per SIMD path.
#pragma once

#include <cstddef>

#include "engine/step_context.hpp"

namespace decant {

// Each runs over particles [begin, end) of the step context's workspace.
struct PbfKernels {
  // rho and lambda from the predicted positions p.
  void (*density)(const StepContext& c, std::size_t begin, std::size_t end);
  // q = p + the position correction (lambda_i + lambda_j + s_corr) grad W.
  void (*position)(const StepContext& c, std::size_t begin, std::size_t end);
  // omega = the SPH curl of the velocities w.v.
  void (*vorticity)(const StepContext& c, std::size_t begin, std::size_t end);
  // The state's velocities: w.v with XSPH viscosity, vorticity confinement and cohesion.
  void (*velocity)(const StepContext& c, std::size_t begin, std::size_t end);
};

const PbfKernels& pbf_kernels(SimdPath path);

}  // namespace decant
