// Engine: scene definitions (solver settings, bounds, containers, fluid blocks) with
// defaults, and their validated loading from JSON (schema v1, see scenes/README.md).
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/container_shape.hpp"
#include "engine/input_limits.hpp"
#include "engine/vec3.hpp"

namespace decant {

struct SolverSettings {
  float time_step = 0.01f;           // s, one control step
  int substeps = 2;                  // solver passes per time step
  int iterations = 4;                // density-constraint iterations per substep
  float particle_spacing = 0.01815f; // m, lattice of the fluid blocks (rest distance)
  float smoothing_radius = 0.033f;   // m, SPH kernel support h
  float viscosity = 0.1f;            // XSPH blend factor per substep
  float vorticity = 0.0f;            // vorticity confinement epsilon, 1/s (a = eps h N x w)
  float cohesion = 0.1f;             // Akinci cohesion coefficient
  float relaxation = 0.01f;          // constraint-force mixing, relative to a full particle
  float over_relaxation = 1.0f;      // scales each Jacobi position correction (SOR factor)
  float tensile_k = 0.1f;            // s_corr strength (relative to a full particle)
  float tensile_dq = 0.2f;           // s_corr reference distance, fraction of h
  int tensile_n = 4;                 // s_corr exponent
  float collision_distance = 0.0033f;// m, particles are kept this far from every surface
  float wall_friction = 0.01f;       // fraction of tangential slip removed at contact
  Vec3 gravity{0.0f, 0.0f, -9.8f};
  float rest_density = 1000.0f;      // kg/m^3, sets particle mass = rho0 * spacing^3
  float max_speed = 1.0f;            // m/s, the controllable container's translation limit
  float max_angular_speed = 3.0f;    // rad/s, its rotation limit
  float jitter = 0.0f;               // m, random offset of seeded particles
  int threads = 2;
  std::uint64_t seed = 0;
  // Fluid particles plus container boundary samples the scene may create (memory guard).
  std::int64_t max_particles = limits::kDefaultParticles;
};
SolverSettings default_solver_settings();

struct BoundsDef {
  Vec3 min{-1.0f, -0.5f, 0.0f};  // min.z is the floor
  Vec3 max{2.0f, 0.5f, 1.5f};
};

struct ContainerDef {
  std::string name;
  Vec3 inner_size{0.2f, 0.2f, 0.2f};  // inner x, y, z extent
  float wall_thickness = 0.02f;        // walls grow outwards, the floor downwards
  Vec3 position{0.0f, 0.0f, 0.0f};     // centre of the inner floor surface
  float angle = 0.0f;                  // rotation about y through position
  bool controllable = false;
  // "pourer" (the controllable container skills move), "target" (the one they pour into)
  // or "" (no role). See scenes/README.md for the rule when no role is given.
  std::string role;

  ContainerShape shape() const { return {inner_size, wall_thickness}; }
  Pose pose() const { return {position.x, position.y, position.z, angle}; }
};

struct FluidBlockDef {
  Vec3 min, max;
};
// Lattice points per axis that make_initial_state seeds a block with (64-bit, so that a
// huge block cannot wrap around; call on a validated scene).
std::array<std::int64_t, 3> fluid_block_lattice(const FluidBlockDef& block, float spacing);

struct SceneDef {
  SolverSettings solver;
  BoundsDef bounds;
  std::vector<ContainerDef> containers;
  std::vector<FluidBlockDef> fluid_blocks;
  // The renderer's default view: "side", "three-quarter" or "ex,ey,ez,tx,ty,tz[,fov]";
  // empty: the renderer's own default. The engine does not read it.
  std::string camera;
  std::string source = "<memory>";  // file the scene came from, for messages

  // Index of the controllable container, or -1.
  int controllable_index() const;
  // Index of the container the controllable one pours into: the one whose role is
  // "target"; without roles, in a scene of exactly two containers, the other one; else -1.
  int target_index() const;
};

// A scene that is malformed; `field` is a JSON path such as "containers[1].inner_size".
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::string field, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
};

// Parses and validates; throws SceneError naming the file and field.
SceneDef load_scene_file(const std::string& path);
SceneDef parse_scene_json(const std::string& text, const std::string& source);
// Checks every value against its documented range (README, "Input limits") and the
// geometry (containers overlapping, fluid inside a wall, ...), and refuses a scene that
// would create more than solver.max_particles particles before any is allocated.
void validate_scene(const SceneDef& scene);
// Fluid particles and (an upper bound of) container boundary samples the scene creates.
struct ParticleBudget {
  std::int64_t fluid = 0, boundary = 0;
  std::int64_t total() const { return fluid + boundary; }
};
ParticleBudget particle_budget(const SceneDef& scene);
// The scene back as JSON text (every field, defaults included).
std::string scene_to_json(const SceneDef& scene);

}  // namespace decant
