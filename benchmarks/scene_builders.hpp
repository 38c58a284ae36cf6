// Benchmarks and tests: scene builders shared by both (DESIGN.md): the dam break used for
// fluid throughput at any particle count, and the shipped tall PourWater scene.
#pragma once

#include <cmath>
#include <string>

#include "engine/scene.hpp"

namespace decant::scenes {

// The settings every throughput figure is measured with: one 5 ms step is one PBF solve
// with 4 iterations, XSPH viscosity and vorticity confinement (no substeps).
inline SolverSettings throughput_solver() {
  SolverSettings s = default_solver_settings();
  s.time_step = 0.005f;
  s.substeps = 1;
  s.iterations = 4;
  s.viscosity = 0.1f;
  s.vorticity = 0.2f;
  s.cohesion = 0.0f;
  return s;
}

// A column of water (k x k x 2k particles, about `particles` in all) standing in one end of
// an open tank three columns long: a dam break.
inline SceneDef dam_break(int particles, SolverSettings solver = throughput_solver()) {
  const int k = std::max(2, static_cast<int>(std::lround(std::cbrt(particles / 2.0))));
  const float d = solver.particle_spacing;
  const float column_x = k * d, column_y = k * d, column_z = 2 * k * d;
  const float wall = 0.02f;
  SceneDef scene;
  scene.solver = solver;
  scene.source = "dam_break(" + std::to_string(particles) + ")";
  ContainerDef tank;
  tank.name = "tank";
  tank.inner_size = {3.0f * column_x + 2 * d, column_y + 2 * d, 1.2f * column_z};
  tank.wall_thickness = wall;
  tank.position = {0, 0, wall};
  scene.containers.push_back(tank);
  const float x0 = -tank.inner_size.x / 2 + d, y0 = -column_y / 2;
  scene.fluid_blocks.push_back({{x0, y0, wall + d / 2}, {x0 + column_x, y0 + column_y, wall + d / 2 + column_z}});
  const float margin = 0.1f;
  scene.bounds.min = {-tank.inner_size.x / 2 - wall - margin, -tank.inner_size.y / 2 - wall - margin, 0.0f};
  scene.bounds.max = {tank.inner_size.x / 2 + wall + margin, tank.inner_size.y / 2 + wall + margin,
                      tank.inner_size.z + wall + margin};
  return scene;
}

// The shipped tall PourWater scene, on which the engine's tests and benchmarks were
// measured (path relative to the repository root; scenes/README.md).
inline SceneDef pour_water_tall(const std::string& root = ".") {
  return load_scene_file(root + "/scenes/pour_water_tall.json");
}

}  // namespace decant::scenes
