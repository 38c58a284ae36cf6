// The container mesh is a closed, outward-oriented solid matching its wall boxes, and
// Embree's segment and closest-point queries on it agree with the analytic geometry.
#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "engine/container.hpp"

namespace decant {
namespace {

ContainerDef glass() {
  ContainerDef c;
  c.name = "glass";
  c.inner_size = {0.26f, 0.20f, 0.28f};
  c.wall_thickness = 0.02f;
  return c;
}

TEST(ContainerMesh, EveryEdgeIsSharedByExactlyTwoTrianglesInOppositeDirections) {
  const ContainerGeometry g(glass(), 0.018f, 0.033f);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Triangle& t : g.triangles())
    for (int k = 0; k < 3; ++k) ++directed[{t.v[k], t.v[(k + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " used twice in one direction";
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << "open edge " << edge.first << "-" << edge.second;
  }
}

TEST(ContainerMesh, EnclosedVolumeEqualsTheWallSolids) {
  const ContainerGeometry g(glass(), 0.018f, 0.033f);
  double volume = 0;  // divergence theorem: sum of signed tetrahedra from the origin
  for (const Triangle& t : g.triangles()) {
    const Vec3 &a = g.vertices()[t.v[0]], &b = g.vertices()[t.v[1]], &c = g.vertices()[t.v[2]];
    volume += dot(a, cross(b, c)) / 6.0;
  }
  double walls = 0;
  for (const Box& w : g.walls())
    walls += double(w.max.x - w.min.x) * (w.max.y - w.min.y) * (w.max.z - w.min.z);
  EXPECT_NEAR(volume, walls, 1e-6 * walls);  // float vertices
  EXPECT_GT(volume, 0.0);  // positive: normals point outwards
}

TEST(ContainerMesh, SegmentIntoAWallHitsItsInnerFaceWithAnInwardFacingNormal) {
  const ContainerGeometry g(glass(), 0.018f, 0.033f);
  const auto hit = g.first_hit({0.0f, 0.0f, 0.1f}, {0.2f, 0.0f, 0.1f});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->point.x, 0.13f, 1e-6f);
  EXPECT_NEAR(hit->normal.x, -1.0f, 1e-6f);  // out of the solid, into the cavity
  EXPECT_FALSE(g.first_hit({0.0f, 0.0f, 0.1f}, {0.12f, 0.05f, 0.2f}).has_value());
}

TEST(ContainerMesh, ClosestPointIsOnTheNearestSurface) {
  const ContainerGeometry g(glass(), 0.018f, 0.033f);
  const auto near_floor = g.closest_point({0.01f, 0.02f, 0.004f}, 0.01f);
  ASSERT_TRUE(near_floor.has_value());
  EXPECT_NEAR(near_floor->distance, 0.004f, 1e-6f);
  EXPECT_NEAR(near_floor->point.z, 0.0f, 1e-6f);
  EXPECT_FALSE(g.closest_point({0.0f, 0.0f, 0.1f}, 0.01f).has_value());
  const auto outside = g.closest_point({0.155f, 0.0f, 0.1f}, 0.01f);  // 5 mm outside the +x wall
  ASSERT_TRUE(outside.has_value());
  EXPECT_NEAR(outside->distance, 0.005f, 1e-6f);
}

TEST(ContainerMesh, BoundarySamplesLieOnTheSurfaceAndHavePositiveVolumes) {
  const ContainerGeometry g(glass(), 0.018f, 0.033f);
  ASSERT_GT(g.boundary_samples().size(), 1000u);
  for (std::size_t i = 0; i < g.boundary_samples().size(); ++i) {
    const auto cp = g.closest_point(g.boundary_samples()[i], 1e-3f);
    ASSERT_TRUE(cp.has_value()) << "sample " << i << " is off the surface";
    EXPECT_LT(cp->distance, 1e-5f);
    EXPECT_GT(g.boundary_volumes()[i], 0.0f);
  }
}

TEST(PoseTransforms, LocalAndWorldAreInverse) {
  const Pose p{0.3f, 0.1f, 0.4f, 1.7f};
  const Vec3 v{0.05f, -0.02f, 0.2f};
  const Vec3 back = p.to_local(p.to_world(v));
  EXPECT_NEAR(back.x, v.x, 1e-6f);
  EXPECT_NEAR(back.y, v.y, 1e-6f);
  EXPECT_NEAR(back.z, v.z, 1e-6f);
  // Positive theta tips the top towards +x.
  const Pose tilted{0, 0, 0, 0.5f};
  EXPECT_GT(tilted.to_world({0, 0, 1}).x, 0.4f);
}

}  // namespace
}  // namespace decant
