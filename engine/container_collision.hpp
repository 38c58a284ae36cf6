// Engine (internal): collision of particle moves with the containers — a vectorised broad
// phase per container, then, for the few moves near a wall, Embree's segment and
// closest-point queries in the container's frame — and the world bounds.
#pragma once

#include <span>

#include "engine/step_context.hpp"

namespace decant {

// Where a move is collided: from (fx, fy, fz) with the containers at pose `from` to
// (x, y, z) with them at pose `to`; (x, y, z) is corrected in place.
struct ParticleMove {
  const float *fx, *fy, *fz;
  float *x, *y, *z;
  std::size_t n;
};

// Corrects each move so that it crosses no wall and ends at least the collision distance
// from every surface and inside the world bounds. Returns how many moves reached Embree.
std::int64_t collide(const Model& model, std::span<const PoseTransform> from, std::span<const PoseTransform> to,
                     const ParticleMove& move);

}  // namespace decant
