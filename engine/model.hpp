// Engine: the immutable Model (everything fixed once a scene is loaded: solver constants,
// kernels, particle mass, container geometry) and the mutable State it steps (SoA).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/container.hpp"
#include "engine/kernels.hpp"
#include "engine/scene.hpp"

namespace decant {

class Model {
 public:
  explicit Model(const SceneDef& scene);

  const SceneDef& scene() const { return scene_; }
  const SolverSettings& solver() const { return scene_.solver; }
  const Box& bounds() const { return bounds_; }
  const Kernels& kernels() const { return kernels_; }
  const std::vector<ContainerGeometry>& containers() const { return containers_; }
  int controllable_index() const { return controllable_; }
  int target_index() const { return target_; }
  // Index of the container with this name, or -1.
  int container_index(const std::string& name) const;

  float particle_mass() const { return mass_; }
  // Kernel sum of a particle inside the seeding lattice: the density the solver holds.
  float rest_density() const { return rest_density_; }
  // Constraint-force mixing term added to the lambda denominator.
  float lambda_epsilon() const { return lambda_epsilon_; }
  // Scale of s_corr (the lambda of a full particle compressed by tensile_k).
  float tensile_scale() const { return tensile_scale_; }
  float tensile_reference_kernel() const { return tensile_w_dq_; }

  // Largest pose change of the controllable container in one step (the scene's speed limits).
  float max_step_translation() const { return scene_.solver.max_speed * scene_.solver.time_step; }
  float max_step_rotation() const { return scene_.solver.max_angular_speed * scene_.solver.time_step; }

 private:
  SceneDef scene_;
  Box bounds_;
  Kernels kernels_;
  std::vector<ContainerGeometry> containers_;
  int controllable_ = -1, target_ = -1;
  float mass_ = 0, rest_density_ = 0, lambda_epsilon_ = 0, tensile_scale_ = 0, tensile_w_dq_ = 0;
};

// Everything that changes from step to step. Cheap to copy: a rollout can be cloned.
struct State {
  std::vector<float> x, y, z;     // positions, m
  std::vector<float> vx, vy, vz;  // velocities, m/s
  std::vector<std::uint32_t> id;  // stable particle identity (the solver reorders)
  std::vector<Pose> container_poses;
  double time = 0;
  std::int64_t step = 0;

  std::size_t size() const { return x.size(); }
  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
};

// Particles seeded on the spacing lattice in every fluid block, containers at their poses.
State make_initial_state(const Model& model);

// A 64-bit FNV-1a hash of positions, velocities and poses (bitwise), in id order.
std::uint64_t state_hash(const State& state);

}  // namespace decant
