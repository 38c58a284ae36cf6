#include "render/container_mesh.hpp"

namespace decant::render {
namespace {

std::array<Vec3, 8> box_corners(const Box& b) {
  std::array<Vec3, 8> c;
  for (int k = 0; k < 8; ++k) c[k] = {k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z};
  return c;
}

}  // namespace

std::vector<GlassVertex> outer_box_triangles(const ContainerView& c) {
  const std::array<Vec3, 8> p = box_corners(c.shape.outer_box());
  struct Face {
    std::array<int, 4> corner;  // counter-clockwise seen from outside
    Vec3 normal;
  };
  const Face faces[6] = {{{0, 2, 3, 1}, {0, 0, -1}}, {{4, 5, 7, 6}, {0, 0, 1}}, {{0, 4, 6, 2}, {-1, 0, 0}},
                         {{1, 3, 7, 5}, {1, 0, 0}},  {{0, 1, 5, 4}, {0, -1, 0}}, {{2, 6, 7, 3}, {0, 1, 0}}};
  std::vector<GlassVertex> out;
  out.reserve(36);
  for (const Face& f : faces)
    for (int k : {0, 1, 2, 0, 2, 3}) {
      const Vec3 local = p[f.corner[k]], world = c.pose.to_world(local), n = c.pose.rotate_to_world(f.normal);
      out.push_back({{world.x, world.y, world.z}, {local.x, local.y, local.z}, {n.x, n.y, n.z}});
    }
  return out;
}

std::vector<std::array<Vec3, 2>> container_edges(const ContainerView& c) {
  std::vector<std::array<Vec3, 2>> edges;
  for (const Box& box : {c.shape.outer_box(), c.shape.cavity()}) {
    const std::array<Vec3, 8> p = box_corners(box);
    // Corners k and k ^ bit differ along one axis: each such pair is an edge.
    for (int k = 0; k < 8; ++k)
      for (int bit : {1, 2, 4})
        if (!(k & bit)) edges.push_back({c.pose.to_world(p[k]), c.pose.to_world(p[k | bit])});
  }
  return edges;
}

}  // namespace decant::render
