// Engine: one time step of Position Based Fluids (Macklin & Mueller 2013) with container
// boundaries, as a fixed pipeline of named, TBB-parallel, gather-only stages.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "engine/model.hpp"

namespace decant {

enum class Stage : int {
  Predict,     // gravity, prediction, moving the containers' boundary samples
  Neighbours,  // grid build, counting sort, neighbour lists
  Density,     // density constraint: rho, lambda
  Position,    // position corrections (lambda_i + lambda_j + s_corr) grad W
  Collision,   // Embree swept test + closest-point push-out, world bounds
  Velocity,    // v = (p* - p) / dt, vorticity confinement, XSPH, cohesion
  Reorder,     // re-sorting particles by grid cell for memory order
  Count
};
std::string_view stage_name(Stage stage);

// Accumulated wall-clock seconds per stage since the last reset.
struct StageProfile {
  std::array<double, static_cast<int>(Stage::Count)> seconds{};
  std::int64_t steps = 0;
  std::int64_t neighbour_overflows = 0;  // neighbours dropped past the per-particle cap
  std::int64_t collision_queries = 0;    // segments that reached Embree
  void reset() { *this = StageProfile{}; }
  double total() const;
};

// Scratch memory of the solver; reused across steps so a step allocates nothing.
struct Workspace;

struct WorkspaceDeleter {
  void operator()(Workspace* w) const;
};
using WorkspacePtr = std::unique_ptr<Workspace, WorkspaceDeleter>;
WorkspacePtr make_workspace(const Model& model);
const StageProfile& workspace_profile(const Workspace& workspace);
void reset_workspace_profile(Workspace& workspace);

// Advances `state` by one time step. The controllable container's pose changes by
// `increment` spread evenly over the substeps. Returns false (and holds the pose) when
// the move is rejected: it would make containers intersect or leave the world bounds.
// Call inside a tbb::task_arena to choose the thread count.
bool step(const Model& model, State& state, Workspace& workspace, const PoseIncrement& increment);

// Whether the controllable container may take this pose (no intersection with another
// container, above the floor, inside the bounds).
bool pose_allowed(const Model& model, const State& state, const Pose& candidate);

// Per-particle SPH density (fluid + boundary contributions), in state order.
std::vector<float> compute_densities(const Model& model, const State& state);

}  // namespace decant
