#include "engine/scene.hpp"

#include "engine/geometry.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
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
  void parse(const json& v, const std::string& at, int& out) const {
    if (!v.is_number_integer()) fail(at, "expected an integer, got " + std::string(v.type_name()));
    out = v.get<int>();
  }
  void parse(const json& v, const std::string& at, std::uint64_t& out) const {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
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

void require_positive(const std::string& file, const std::string& field, double value) {
  if (!(value > 0)) throw SceneError(file, field, "must be positive");
}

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
  } catch (const json::parse_error& e) {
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

void validate_scene(const SceneDef& scene) {
  const std::string& f = scene.source;
  const SolverSettings& s = scene.solver;
  require_positive(f, "solver.time_step", s.time_step);
  if (s.substeps < 1) throw SceneError(f, "solver.substeps", "must be at least 1");
  if (s.iterations < 1) throw SceneError(f, "solver.iterations", "must be at least 1");
  require_positive(f, "solver.particle_spacing", s.particle_spacing);
  require_positive(f, "solver.smoothing_radius", s.smoothing_radius);
  if (s.smoothing_radius <= s.particle_spacing)
    throw SceneError(f, "solver.smoothing_radius", "must exceed solver.particle_spacing");
  if (s.smoothing_radius > 3.0f * s.particle_spacing)
    throw SceneError(f, "solver.smoothing_radius", "must be at most 3 particle spacings (neighbour lists are capped)");
  if (s.viscosity < 0 || s.viscosity > 1) throw SceneError(f, "solver.viscosity", "must be in [0, 1]");
  if (s.vorticity < 0) throw SceneError(f, "solver.vorticity", "must not be negative");
  if (s.cohesion < 0) throw SceneError(f, "solver.cohesion", "must not be negative");
  if (s.relaxation <= 0) throw SceneError(f, "solver.relaxation", "must be positive");
  if (s.over_relaxation <= 0 || s.over_relaxation >= 2)
    throw SceneError(f, "solver.over_relaxation", "must be in (0, 2)");
  if (s.tensile_k < 0) throw SceneError(f, "solver.tensile_k", "must not be negative");
  if (s.tensile_dq <= 0 || s.tensile_dq >= 1) throw SceneError(f, "solver.tensile_dq", "must be in (0, 1)");
  if (s.tensile_n < 1 || s.tensile_n > 8) throw SceneError(f, "solver.tensile_n", "must be in 1..8");
  require_positive(f, "solver.collision_distance", s.collision_distance);
  if (s.collision_distance >= 0.5f * s.particle_spacing)
    throw SceneError(f, "solver.collision_distance", "must be below half the particle spacing");
  if (s.wall_friction < 0 || s.wall_friction > 1) throw SceneError(f, "solver.wall_friction", "must be in [0, 1]");
  require_positive(f, "solver.rest_density", s.rest_density);
  require_positive(f, "solver.max_speed", s.max_speed);
  require_positive(f, "solver.max_angular_speed", s.max_angular_speed);
  if (s.jitter < 0 || s.jitter >= 0.5f * s.particle_spacing)
    throw SceneError(f, "solver.jitter", "must be in [0, half the particle spacing)");
  if (s.threads < 1) throw SceneError(f, "solver.threads", "must be at least 1");

  const BoundsDef& b = scene.bounds;
  if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z))
    throw SceneError(f, "bounds", "min must be below max on every axis");
  const double cells = std::ceil((b.max.x - b.min.x) / s.smoothing_radius + 1) *
                       std::ceil((b.max.y - b.min.y) / s.smoothing_radius + 1) *
                       std::ceil((b.max.z - b.min.z) / s.smoothing_radius + 1);
  if (cells > 64e6) throw SceneError(f, "bounds", "too large for the neighbour grid (over 64 million cells)");

  std::set<std::string> names;
  int controllable = 0, targets = 0;
  for (std::size_t i = 0; i < scene.containers.size(); ++i) {
    const ContainerDef& c = scene.containers[i];
    const std::string at = "containers[" + std::to_string(i) + "]";
    if (c.name.empty()) throw SceneError(f, at + ".name", "must not be empty");
    if (c.name.find_first_of(" ,\t\n\"") != std::string::npos)
      throw SceneError(f, at + ".name", "must not contain spaces, commas or quotes");
    if (!names.insert(c.name).second) throw SceneError(f, at + ".name", "duplicate name '" + c.name + "'");
    for (int k = 0; k < 3; ++k) {
      const float v = k == 0 ? c.inner_size.x : k == 1 ? c.inner_size.y : c.inner_size.z;
      if (!(v > 0)) throw SceneError(f, at + ".inner_size[" + std::to_string(k) + "]", "must be positive");
    }
    if (c.wall_thickness < s.particle_spacing * 0.5f)
      throw SceneError(f, at + ".wall_thickness", "must be at least half the particle spacing");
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
  }
}

SceneDef load_scene_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, "", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scene_json(buffer.str(), path);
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
                    {"seed", s.seed}};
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
