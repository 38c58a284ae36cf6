// Engine (internal): the containers' boundary samples (Akinci et al. 2012) in world space:
// laid out once per Model, moved with their containers every substep.
#pragma once

#include <span>

#include "engine/step_context.hpp"

namespace decant {

// The samples of every container of the model with their volumes, positions unset.
WorldBoundarySamples make_world_boundary_samples(const Model& model);

// Places each container's samples at its pose `to`, with the velocity of the move from
// pose `from` over dt.
void place_boundary_samples(const Model& model, std::span<const PoseTransform> from,
                            std::span<const PoseTransform> to, float dt, WorldBoundarySamples& samples);

}  // namespace decant
