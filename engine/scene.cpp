#include "engine/scene.hpp"

#include "engine/geometry.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace decant {

using nlohmann::json;

SolverSettings default_solver_settings() { return SolverSettings{}; }

SceneError::SceneError(std::string file, std::string field, const std::string& message)
    : std::runtime_error(file + ": " + (field.empty() ? std::string() : field + ": ") + message),
      file_(std::move(file)),
      field_(std::move(field)) {}

int SceneDef::controllable_index() const {
  for (std::size_t i = 0; i < containers.size(); ++i)
    if (containers[i].controllable) return static_cast<int>(i);
  return -1;
}

int SceneDef::target_index() const {
  for (std::size_t i = 0; i < containers.size(); ++i)
    if (containers[i].role == "target") return static_cast<int>(i);
  // The fallback for scenes without roles: two containers leave no doubt.
  const int c = controllable_index();
  if (c < 0 || containers.size() != 2) return -1;
  return c == 0 ? 1 : 0;
}

namespace {

// Reads one JSON object, field by field, remembering the path for messages and
// rejecting keys nobody asked for.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string path, const std::string& file)
      : object_(object), path_(std::move(path)), file_(file) {
    if (!object_.is_object()) fail(path_, "expected an object");
  }

  template <class T>
  void read(const char* key, T& out) {
    seen_.insert(key);
    auto it = object_.find(key);
    if (it == object_.end()) return;
    parse(*it, field(key), out);
  }
  template <class T>
  void require(const char* key, T& out) {
    if (!object_.contains(key)) fail(field(key), "is required");
    read(key, out);
  }
  void known(const char* key) { seen_.insert(key); }
  bool has(const char* key) const { return object_.contains(key); }
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!seen_.count(it.key())) fail(field(it.key().c_str()), "unknown key");
  }
  std::string field(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& at, const std::string& message) const {
    throw SceneError(file_, at, message);
  }

  void parse(const json& v, const std::string& at, float& out) const {
    if (!v.is_number()) fail(at, "expected a number, got " + std::string(v.type_name()));
    out = v.get<float>();
    if (!std::isfinite(out)) fail(at, "must be finite");
  }
  // Integers are read at full width and never narrowed: 4294967297 is out of range, not 1.
  void parse(const json& v, const std::string& at, std::int64_t& out) const {
    if (!v.is_number_integer()) fail(at, "expected an integer, got " + std::string(v.type_name()));
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t{INT64_MAX}) fail(at, "integer out of range");
    out = v.get<std::int64_t>();
  }
  void parse(const json& v, const std::string& at, int& out) const {
    std::int64_t wide = 0;
    parse(v, at, wide);
    if (wide < INT_MIN || wide > INT_MAX) fail(at, "integer " + std::to_string(wide) + " out of range");
    out = static_cast<int>(wide);
  }
  void parse(const json& v, const std::string& at, std::uint64_t& out) const {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
      fail(at, "expected a non-negative integer, got " + std::string(v.type_name()));
    out = v.get<std::uint64_t>();
  }
  void parse(const json& v, const std::string& at, bool& out) const {
    if (!v.is_boolean()) fail(at, "expected true or false, got " + std::string(v.type_name()));
    out = v.get<bool>();
  }
  void parse(const json& v, const std::string& at, std::string& out) const {
    if (!v.is_string()) fail(at, "expected a string, got " + std::string(v.type_name()));
    out = v.get<std::string>();
  }
  void parse(const json& v, const std::string& at, Vec3& out) const {
    if (!v.is_array() || v.size() != 3) fail(at, "expected an array of 3 numbers");
    parse(v[0], at + "[0]", out.x);
    parse(v[1], at + "[1]", out.y);
    parse(v[2], at + "[2]", out.z);
  }

 private:
  const json& object_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

// Whether the axis-aligned world box intersects any wall solid of container c.
bool block_hits_walls(const FluidBlockDef& block, const ContainerDef& c) {
  const Box world_block{block.min, block.max};
  for (const Box& w : c.shape().walls())
    if (posed_boxes_overlap(world_block, Pose{}, w, c.pose())) return true;
  return false;
}

}  // namespace

SceneDef parse_scene_json(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    throw SceneError(source, "", std::string("not valid JSON: ") + e.what());
  }
  SceneDef scene;
  scene.source = source;
  ObjectReader top(root, "", source);
  int version = 1;
  top.read("version", version);
  if (version != 1) top.fail("version", "only schema version 1 is known");
  if (root.contains("solver")) {
    ObjectReader r(root["solver"], "solver", source);
    SolverSettings& s = scene.solver;
    r.read("time_step", s.time_step);
    r.read("substeps", s.substeps);
    r.read("iterations", s.iterations);
    r.read("particle_spacing", s.particle_spacing);
    r.read("smoothing_radius", s.smoothing_radius);
    r.read("viscosity", s.viscosity);
    r.read("vorticity", s.vorticity);
    r.read("cohesion", s.cohesion);
    r.read("relaxation", s.relaxation);
    r.read("over_relaxation", s.over_relaxation);
    r.read("tensile_k", s.tensile_k);
    r.read("tensile_dq", s.tensile_dq);
    r.read("tensile_n", s.tensile_n);
    r.read("collision_distance", s.collision_distance);
    r.read("wall_friction", s.wall_friction);
    r.read("gravity", s.gravity);
    r.read("rest_density", s.rest_density);
    r.read("max_speed", s.max_speed);
    r.read("max_angular_speed", s.max_angular_speed);
    r.read("jitter", s.jitter);
    r.read("threads", s.threads);
    r.read("seed", s.seed);
    r.read("max_particles", s.max_particles);
    r.finish();
  }
  if (root.contains("bounds")) {
    ObjectReader r(root["bounds"], "bounds", source);
    r.read("min", scene.bounds.min);
    r.read("max", scene.bounds.max);
    r.finish();
  }
  if (!root.contains("containers")) top.fail("containers", "is required");
  if (!root["containers"].is_array()) top.fail("containers", "expected an array");
  for (std::size_t i = 0; i < root["containers"].size(); ++i) {
    ObjectReader r(root["containers"][i], "containers[" + std::to_string(i) + "]", source);
    ContainerDef c;
    r.require("name", c.name);
    r.read("inner_size", c.inner_size);
    r.read("wall_thickness", c.wall_thickness);
    r.read("position", c.position);
    r.read("angle", c.angle);
    r.read("controllable", c.controllable);
    r.read("role", c.role);
    if (c.role == "pourer") {
      if (r.has("controllable") && !c.controllable)
        r.fail(r.field("controllable"), "must not be false for the container whose role is \"pourer\"");
      c.controllable = true;
    }
    r.finish();
    scene.containers.push_back(c);
  }
  if (!root.contains("fluid_blocks")) top.fail("fluid_blocks", "is required");
  if (!root["fluid_blocks"].is_array()) top.fail("fluid_blocks", "expected an array");
  for (std::size_t i = 0; i < root["fluid_blocks"].size(); ++i) {
    ObjectReader r(root["fluid_blocks"][i], "fluid_blocks[" + std::to_string(i) + "]", source);
    FluidBlockDef b;
    r.require("min", b.min);
    r.require("max", b.max);
    r.finish();
    scene.fluid_blocks.push_back(b);
  }
  top.read("camera", scene.camera);
  for (const char* key : {"solver", "bounds", "containers", "fluid_blocks"}) top.known(key);
  top.finish();
  validate_scene(scene);
  return scene;
}

namespace {
constexpr std::int64_t kManyParticles = 9'000'000'000'000'000'000;  // counts saturate here
}  // namespace

std::array<std::int64_t, 3> fluid_block_lattice(const FluidBlockDef& block, float spacing) {
  // Lattice points at half a spacing inside the block, so a block tiles its box.
  const auto count = [spacing](float extent) {
    const float n = std::floor(extent / spacing + 1e-4f);
    return n >= 1 ? (n < 9e18f ? static_cast<std::int64_t>(n) : kManyParticles) : 1;
  };
  return {count(block.max.x - block.min.x), count(block.max.y - block.min.y), count(block.max.z - block.min.z)};
}

namespace {

// Points of the container's boundary sampling (container.cpp: every face of the solid on
// a grid no coarser than the spacing), counting shared edges twice: an upper bound.
double boundary_samples_bound(const ContainerDef& c, double spacing) {
  const double a = c.inner_size.x / 2.0, b = c.inner_size.y / 2.0, H = c.inner_size.z, t = c.wall_thickness;
  const double A = a + t, B = b + t;
  const double faces[][2] = {{2 * A, 2 * B}, {2 * B, H + t}, {2 * B, H + t}, {2 * A, H + t}, {2 * A, H + t},
                             {t, 2 * B},     {t, 2 * B},     {2 * a, t},     {2 * a, t},     {2 * b, H},
                             {2 * b, H},     {2 * a, H},     {2 * a, H},     {2 * a, 2 * b}};
  double total = 0;
  for (const auto& f : faces) total += (std::ceil(f[0] / spacing) + 1) * (std::ceil(f[1] / spacing) + 1);
  return total;
}

std::int64_t clamp_count(double n) { return n < 9e18 ? static_cast<std::int64_t>(n) : kManyParticles; }

// "must be in [lo, hi] unit (got v)" unless lo <= v <= hi (NaN fails too).
void require_range(const std::string& file, const std::string& field, double value, double lo, double hi,
                   const char* unit = "") {
  if (lo <= value && value <= hi) return;
  std::ostringstream msg;
  msg << "must be in [" << lo << ", " << hi << "]" << unit << " (got " << value << ")";
  throw SceneError(file, field, msg.str());
}

void require_vector_range(const std::string& file, const std::string& field, const Vec3& v, double bound,
                          const char* unit) {
  const float values[3] = {v.x, v.y, v.z};
  for (int k = 0; k < 3; ++k)
    require_range(file, field + "[" + std::to_string(k) + "]", values[k], -bound, bound, unit);
}

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

bool boxes_overlap(const FluidBlockDef& p, const FluidBlockDef& q) {
  return p.min.x < q.max.x && q.min.x < p.max.x && p.min.y < q.max.y && q.min.y < p.max.y && p.min.z < q.max.z &&
         q.min.z < p.max.z;
}

}  // namespace

ParticleBudget particle_budget(const SceneDef& scene) {
  const double d = scene.solver.particle_spacing;
  double fluid = 0, boundary = 0;
  for (const FluidBlockDef& b : scene.fluid_blocks) {
    const auto n = fluid_block_lattice(b, scene.solver.particle_spacing);
    fluid += static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]);
  }
  for (const ContainerDef& c : scene.containers) boundary += boundary_samples_bound(c, d);
  return {clamp_count(fluid), clamp_count(boundary)};
}

void validate_scene(const SceneDef& scene) {
  const std::string& f = scene.source;
  const SolverSettings& s = scene.solver;
  // Ranges in which the solver is meant to work; each stops a value that breaks it (a
  // time step of 1e30 or 1e-39, a cohesion of 1e30 drive positions to infinity).
  require_range(f, "solver.time_step", s.time_step, 1e-4, 0.1, " s");
  require_range(f, "solver.substeps", s.substeps, 1, 100);
  require_range(f, "solver.iterations", s.iterations, 1, 100);
  require_range(f, "solver.particle_spacing", s.particle_spacing, 1e-3, 1, " m");
  if (!(s.smoothing_radius > s.particle_spacing))
    throw SceneError(f, "solver.smoothing_radius", "must exceed solver.particle_spacing");
  if (s.smoothing_radius > 3.0f * s.particle_spacing)
    throw SceneError(f, "solver.smoothing_radius", "must be at most 3 particle spacings (neighbour lists are capped)");
  require_range(f, "solver.viscosity", s.viscosity, 0, 1);
  require_range(f, "solver.vorticity", s.vorticity, 0, 1000, " 1/s");
  require_range(f, "solver.cohesion", s.cohesion, 0, 10);
  if (!(s.relaxation > 0)) throw SceneError(f, "solver.relaxation", "must be positive");
  require_range(f, "solver.relaxation", s.relaxation, 0, 1000);
  if (!(s.over_relaxation > 0 && s.over_relaxation < 2))
    throw SceneError(f, "solver.over_relaxation", "must be in (0, 2)");
  require_range(f, "solver.tensile_k", s.tensile_k, 0, 10);
  if (!(s.tensile_dq > 0 && s.tensile_dq < 1)) throw SceneError(f, "solver.tensile_dq", "must be in (0, 1)");
  if (s.tensile_n < 1 || s.tensile_n > 8) throw SceneError(f, "solver.tensile_n", "must be in 1..8");
  if (!(s.collision_distance > 0)) throw SceneError(f, "solver.collision_distance", "must be positive");
  if (s.collision_distance >= 0.5f * s.particle_spacing)
    throw SceneError(f, "solver.collision_distance", "must be below half the particle spacing");
  require_range(f, "solver.wall_friction", s.wall_friction, 0, 1);
  require_vector_range(f, "solver.gravity", s.gravity, 1000, " m/s^2");
  require_range(f, "solver.rest_density", s.rest_density, 1, 1e5, " kg/m^3");
  if (!(s.max_speed > 0)) throw SceneError(f, "solver.max_speed", "must be positive");
  require_range(f, "solver.max_speed", s.max_speed, 0, 100, " m/s");
  if (!(s.max_angular_speed > 0)) throw SceneError(f, "solver.max_angular_speed", "must be positive");
  require_range(f, "solver.max_angular_speed", s.max_angular_speed, 0, 100, " rad/s");
  if (!(s.jitter >= 0 && s.jitter < 0.5f * s.particle_spacing))
    throw SceneError(f, "solver.jitter", "must be in [0, half the particle spacing)");
  require_range(f, "solver.threads", s.threads, 1, limits::kThreads);
  require_range(f, "solver.max_particles", static_cast<double>(s.max_particles), 1,
                static_cast<double>(limits::kParticlesCeiling));

  const BoundsDef& b = scene.bounds;
  require_vector_range(f, "bounds.min", b.min, 1000, " m");
  require_vector_range(f, "bounds.max", b.max, 1000, " m");
  if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z))
    throw SceneError(f, "bounds", "min must be below max on every axis");
  const double cells = std::ceil((b.max.x - b.min.x) / s.smoothing_radius + 1) *
                       std::ceil((b.max.y - b.min.y) / s.smoothing_radius + 1) *
                       std::ceil((b.max.z - b.min.z) / s.smoothing_radius + 1);
  if (cells > 64e6) throw SceneError(f, "bounds", "too large for the neighbour grid (over 64 million cells)");

  // Pairwise checks below are quadratic: bound the counts.
  if (scene.containers.size() > 64) throw SceneError(f, "containers", "at most 64 containers");
  if (scene.fluid_blocks.size() > 1024) throw SceneError(f, "fluid_blocks", "at most 1024 fluid blocks");
  std::set<std::string> names;
  int controllable = 0, targets = 0;
  for (std::size_t i = 0; i < scene.containers.size(); ++i) {
    const ContainerDef& c = scene.containers[i];
    const std::string at = "containers[" + std::to_string(i) + "]";
    if (!valid_name(c.name))
      throw SceneError(f, at + ".name", "must be 1 to 64 characters of A-Z a-z 0-9 _ - . (it names CSV columns)");
    if (!names.insert(c.name).second) throw SceneError(f, at + ".name", "duplicate name '" + c.name + "'");
    for (int k = 0; k < 3; ++k) {
      const float v = k == 0 ? c.inner_size.x : k == 1 ? c.inner_size.y : c.inner_size.z;
      if (!(v > 0)) throw SceneError(f, at + ".inner_size[" + std::to_string(k) + "]", "must be positive");
    }
    require_vector_range(f, at + ".inner_size", c.inner_size, 100, " m");
    if (!(c.wall_thickness >= s.particle_spacing * 0.5f))
      throw SceneError(f, at + ".wall_thickness", "must be at least half the particle spacing");
    require_range(f, at + ".wall_thickness", c.wall_thickness, 0, 1, " m");
    require_vector_range(f, at + ".position", c.position, 1000, " m");
    require_range(f, at + ".angle", c.angle, -std::numbers::pi, std::numbers::pi, " rad");
    if (c.controllable) ++controllable;
    if (c.role != "" && c.role != "pourer" && c.role != "target")
      throw SceneError(f, at + ".role", "must be \"pourer\" or \"target\", not \"" + c.role + "\"");
    if (c.role == "pourer" && !c.controllable)
      throw SceneError(f, at + ".role", "the \"pourer\" must be controllable");
    if (c.role == "target") {
      if (c.controllable) throw SceneError(f, at + ".role", "the \"target\" cannot be controllable");
      if (++targets > 1) throw SceneError(f, at + ".role", "a second container with role \"target\"");
    }
    const Box box = world_bounds(c.shape().outer_box(), c.pose());
    if (box.min.x < b.min.x || box.max.x > b.max.x || box.min.y < b.min.y || box.max.y > b.max.y ||
        box.max.z > b.max.z)
      throw SceneError(f, at + ".position", "container reaches outside the bounds");
    // A container stands on the floor: only its own floor slab may sink into it.
    if (box.min.z < b.min.z - c.wall_thickness * 1.001f)
      throw SceneError(f, at + ".position", "container reaches below the floor (bounds.min.z) by more than its wall");
    for (std::size_t j = 0; j < i; ++j)
      if (posed_boxes_overlap(c.shape().outer_box(), c.pose(), scene.containers[j].shape().outer_box(),
                              scene.containers[j].pose()))
        throw SceneError(f, at + ".position",
                         "container '" + c.name + "' overlaps container '" + scene.containers[j].name + "'");
  }
  if (controllable > 1) throw SceneError(f, "containers", "at most one container may be controllable");
  if (controllable == 1 && targets == 0 && scene.containers.size() > 2)
    throw SceneError(f, "containers",
                     std::to_string(scene.containers.size()) + " containers and none has \"role\": \"target\": "
                     "name the container the pourer pours into");

  for (std::size_t i = 0; i < scene.fluid_blocks.size(); ++i) {
    const FluidBlockDef& blk = scene.fluid_blocks[i];
    const std::string at = "fluid_blocks[" + std::to_string(i) + "]";
    if (!(blk.min.x < blk.max.x && blk.min.y < blk.max.y && blk.min.z < blk.max.z))
      throw SceneError(f, at, "min must be below max on every axis");
    if (blk.min.x < b.min.x || blk.min.y < b.min.y || blk.min.z < b.min.z || blk.max.x > b.max.x ||
        blk.max.y > b.max.y || blk.max.z > b.max.z)
      throw SceneError(f, at, "block reaches outside the bounds");
    for (const ContainerDef& c : scene.containers)
      if (block_hits_walls(blk, c))
        throw SceneError(f, at, "block intersects a wall of container '" + c.name + "'");
    // Overlapping blocks would seed particles on top of each other, which explode apart.
    for (std::size_t j = 0; j < i; ++j)
      if (boxes_overlap(blk, scene.fluid_blocks[j]))
        throw SceneError(f, at, "block overlaps fluid_blocks[" + std::to_string(j) + "]");
  }

  // Refused before anything is allocated, with what it would cost.
  const ParticleBudget budget = particle_budget(scene);
  if (budget.total() > s.max_particles) {
    std::ostringstream msg;
    msg << "the scene would create " << budget.fluid << " fluid particles";
    if (budget.boundary > 0) msg << " and up to " << budget.boundary << " container boundary samples";
    msg << ", needing about "
        << format_bytes(static_cast<double>(budget.total()) * limits::kBytesPerParticle) << " of memory; that is over "
        << "the limit of " << s.max_particles << " (set solver.max_particles to raise it, up to "
        << limits::kParticlesCeiling << ")";
    throw SceneError(f, "fluid_blocks", msg.str());
  }
}

SceneDef load_scene_file(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path, input_file_limit(limits::kJsonFileBytes), "a scene");
  } catch (const InputFileError& e) {
    throw SceneError(path, "", e.reason());
  }
  return parse_scene_json(text, path);
}

std::string scene_to_json(const SceneDef& scene) {
  auto vec = [](const Vec3& v) { return json::array({v.x, v.y, v.z}); };
  const SolverSettings& s = scene.solver;
  json root;
  root["version"] = 1;
  root["solver"] = {{"time_step", s.time_step},
                    {"substeps", s.substeps},
                    {"iterations", s.iterations},
                    {"particle_spacing", s.particle_spacing},
                    {"smoothing_radius", s.smoothing_radius},
                    {"viscosity", s.viscosity},
                    {"vorticity", s.vorticity},
                    {"cohesion", s.cohesion},
                    {"relaxation", s.relaxation},
                    {"over_relaxation", s.over_relaxation},
                    {"tensile_k", s.tensile_k},
                    {"tensile_dq", s.tensile_dq},
                    {"tensile_n", s.tensile_n},
                    {"collision_distance", s.collision_distance},
                    {"wall_friction", s.wall_friction},
                    {"gravity", vec(s.gravity)},
                    {"rest_density", s.rest_density},
                    {"max_speed", s.max_speed},
                    {"max_angular_speed", s.max_angular_speed},
                    {"jitter", s.jitter},
                    {"threads", s.threads},
                    {"seed", s.seed},
                    {"max_particles", s.max_particles}};
  root["bounds"] = {{"min", vec(scene.bounds.min)}, {"max", vec(scene.bounds.max)}};
  root["containers"] = json::array();
  for (const ContainerDef& c : scene.containers) {
    json container = {{"name", c.name},
                      {"inner_size", vec(c.inner_size)},
                      {"wall_thickness", c.wall_thickness},
                      {"position", vec(c.position)},
                      {"angle", c.angle},
                      {"controllable", c.controllable}};
    if (!c.role.empty()) container["role"] = c.role;
    root["containers"].push_back(container);
  }
  root["fluid_blocks"] = json::array();
  for (const FluidBlockDef& b : scene.fluid_blocks)
    root["fluid_blocks"].push_back({{"min", vec(b.min)}, {"max", vec(b.max)}});
  if (!scene.camera.empty()) root["camera"] = scene.camera;
  return root.dump(2) + "\n";
}

}  // namespace decant
