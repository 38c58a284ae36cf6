// Engine (internal): the containers' boundary samples (engine/container.hpp) in world space:
// laid out once per Model, moved with their containers every substep.
#pragma once

#include <span>

#include "engine/step_context.hpp"

namespace decant {

// The samples of every container of the model with their masses, positions unset.
WorldBoundarySamples make_world_boundary_samples(const Model& model);

// Places each container's samples, and turns their normals, at its pose.
void place_boundary_samples(const Model& model, std::span<const PoseTransform> poses, WorldBoundarySamples& samples);

}  // namespace decant
