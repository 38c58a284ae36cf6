// Render: a container as the renderer draws it — the front-facing outer box the glass shader
// ray-casts from, and the 24 edges of the solid (outer box and cavity) drawn as dark lines.
#pragma once

#include <array>
#include <vector>

#include "render/render_view.hpp"

namespace decant::render {

struct GlassVertex {
  std::array<float, 3> world;   // m
  std::array<float, 3> local;   // m, the container's frame (engine/container.hpp)
  std::array<float, 3> normal;  // world, unit, out of the box
};

// The outer box [-A,A]x[-B,B]x[-t,h] (top included, the ray enters the cavity through it):
// 6 faces, two triangles each, counter-clockwise seen from outside.
std::vector<GlassVertex> outer_box_triangles(const ContainerView& container);

// The solid's edges in world coordinates: the outer box's 12 and the cavity's 12.
std::vector<std::array<Vec3, 2>> container_edges(const ContainerView& container);

}  // namespace decant::render
