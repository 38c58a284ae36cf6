// Render tests: helpers shared by the renderer's tests — the PourWater scene at rest, a side
// camera with known parameters, and classifiers for water and glass-wall pixels.
#pragma once

#include <memory>
#include <string>

#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"

namespace decant::render::test {

// The shipped scene, stepped `steps` times from rest (once per test binary; read-only).
inline const Simulation& pour_water_after(int steps) {
  static std::unique_ptr<Simulation> sim;
  static int stepped = 0;
  if (!sim) sim = std::make_unique<Simulation>(load_scene_file("scenes/pour_water.json"));
  if (steps < stepped) throw std::logic_error("pour_water_after: steps must not decrease");
  for (; stepped < steps; ++stepped) sim->step();
  return *sim;
}

// Orthographic, looking along +y at (cx, 0, cz): column of world x is
// (x - cx) / (height_m * aspect) * width + width / 2.
inline Camera orthographic_side_camera(float cx, float cz, float height_m) {
  Camera c;
  c.orthographic = true;
  c.ortho_height = height_m;
  c.target = {cx, 0, cz};
  c.eye = {cx, -3, cz};
  c.near_plane = 0.5f;
  c.far_plane = 6;
  return c;
}

inline float column_of(float x, float cx, float height_m, int width, int height) {
  return (x - cx) / (height_m * width / height) * width + 0.5f * width;
}
inline float row_of(float z, float cz, float height_m, int height) { return 0.5f * height - (z - cz) / height_m * height; }

// Water is drawn blue; no glass tint, floor or background is.
inline bool is_water(Rgb c) { return c.b > c.r + 30 && c.b > c.g + 25; }
// The pourer's amber glass seen edge-on (30 cm of it) is strongly orange.
inline bool is_dense_amber(Rgb c) { return c.r > c.b + 100; }

}  // namespace decant::render::test
