// Engine (internal): neighbour search. The particles are re-sorted by grid cell every
// substep (memory order follows space), then each gets its lists of fluid neighbours and
// of container boundary samples within h.
#pragma once

#include <span>

#include "engine/step_context.hpp"

namespace decant {

// The Reorder stage: bins the predicted positions in w.grid (cell size h, over their
// bounding box) and permutes every per-particle array of w and of `state` into cell order.
void sort_by_cell(Workspace& w, State& state);

// The Neighbours stage: fills w.neighbours from the predicted positions, with the
// containers at `poses`. Returns the number of particles that had more neighbours than a
// list holds (those found last were left out).
std::int64_t find_neighbours(const Model& model, std::span<const PoseTransform> poses, Workspace& w);

}  // namespace decant
