// Engine: scenes built in code, shared by the tests and the benchmarks: the dam break (a
// water column of any particle count in an open tank) and the shipped tall PourWater scene.
#pragma once

#include <string>

#include "engine/scene.hpp"

namespace decant::scenes {

// The settings the throughput figures are measured with: one 5 ms step is one PBF solve
// with 4 iterations, XSPH viscosity and vorticity confinement (no substeps, no cohesion).
SolverSettings throughput_solver();

// A column of water (k x k x 2k particles, about `particles` in all) standing in one end of
// an open tank three columns long, walls max(2 cm, one spacing) thick: a dam break.
SceneDef dam_break(int particles, const SolverSettings& solver = throughput_solver());

// The shipped tall PourWater scene, on which the engine's tests and benchmarks were
// measured (path relative to the repository root; scenes/README.md).
SceneDef pour_water_tall(const std::string& root = ".");

}  // namespace decant::scenes
