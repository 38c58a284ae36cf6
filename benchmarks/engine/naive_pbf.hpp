// Benchmarks: a naive Position Based Fluids solver, the in-run baseline the engine's speed
// is reported against. Written the straightforward way on purpose — array-of-structs
// particles, a hashed uniform grid (Teschner et al. 2003) rebuilt each step, a std::vector
// of neighbours per particle, scalar kernels, one tbb::parallel_for per pass — but with the
// same algorithm as the engine: the same kernels and constants (from the Model), the same
// iterations, unilateral density constraint with s_corr, vorticity confinement, XSPH. Walls
// are the first container's cavity as a box clamp (no boundary particles, no Embree): less
// work than the engine does, so the reported ratio is conservative.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/model.hpp"

namespace decant::bench {

class NaivePbf {
 public:
  // The model's first container must be upright; the fluid is the model's initial state.
  explicit NaivePbf(const Model& model);
  void step();  // run inside a tbb::task_arena to choose the threads
  std::size_t size() const { return x_.size(); }
  const std::vector<Vec3>& positions() const { return x_; }

 private:
  std::uint32_t bucket(int ix, int iy, int iz) const;
  int cell(float v) const;

  const Model& model_;
  Box walls_;  // the cavity in world space, shrunk by the collision distance
  std::vector<Vec3> x_, v_, p_, dp_, omega_;
  std::vector<float> lambda_;
  std::vector<std::vector<std::uint32_t>> neighbours_;
  std::vector<std::uint32_t> bucket_start_, bucket_particles_;
};

}  // namespace decant::bench
