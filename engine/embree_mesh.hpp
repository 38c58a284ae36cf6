// Engine (internal): a static triangle mesh in an Embree 3 scene, answering the two
// queries collision needs: the first surface crossed by a segment, and the closest point.
#pragma once

#include <optional>
#include <stdexcept>
#include <vector>

#include "engine/container.hpp"

namespace decant {

// A query with a non-finite point or segment (a diverged particle): thrown instead of
// handing it to Embree, which aborts on such a ray.
class SimulationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EmbreeMesh {
 public:
  EmbreeMesh(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
             const std::vector<Vec3>& normals);
  ~EmbreeMesh();
  EmbreeMesh(const EmbreeMesh&) = delete;
  EmbreeMesh& operator=(const EmbreeMesh&) = delete;

  std::optional<SurfaceHit> first_hit(const Vec3& from, const Vec3& to) const;
  std::optional<ClosestPoint> closest_point(const Vec3& p, float max_distance) const;

 private:
  struct Impl;
  Impl* impl_;
};

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace decant
