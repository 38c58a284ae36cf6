// Engine: the geometry of an open-topped thin-walled container in its own frame: the
// wall solids, the closed triangle mesh Embree collides against, and boundary samples.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/container_shape.hpp"
#include "engine/scene.hpp"
#include "engine/vec3.hpp"

namespace decant {

struct Triangle {
  std::array<std::uint32_t, 3> v;
};

struct SurfaceHit {
  float distance = 0;  // along the segment
  Vec3 point;
  Vec3 normal;  // unit, pointing out of the solid
};

struct ClosestPoint {
  Vec3 point;
  Vec3 normal;  // unit outward normal of the closest triangle
  float distance = 0;
};

class CellGrid;    // engine/cell_grid.hpp
class EmbreeMesh;  // engine/embree_mesh.hpp

// In the frame of engine/container_shape.hpp: the solid is the outer box minus the cavity.
class ContainerGeometry {
 public:
  ContainerGeometry(const ContainerDef& def, float sample_spacing, float smoothing_radius);
  ~ContainerGeometry();
  ContainerGeometry(ContainerGeometry&&) noexcept;
  ContainerGeometry& operator=(ContainerGeometry&&) noexcept;

  const std::string& name() const { return name_; }
  bool controllable() const { return controllable_; }
  const ContainerShape& shape() const { return shape_; }
  Vec3 inner_size() const { return shape_.inner_size; }
  float wall_thickness() const { return shape_.wall_thickness; }
  const Box& inner_box() const { return inner_; }  // the cavity
  const Box& outer_box() const { return outer_; }
  const std::array<Box, 5>& walls() const { return walls_; }

  bool inside_inner_volume(const Vec3& local) const { return inner_.contains(local); }
  bool inside_solid(const Vec3& local) const;

  // Closed, consistently oriented (outward) surface mesh of the solid.
  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }

  // Embree queries in the local frame (thread-safe).
  std::optional<SurfaceHit> first_hit(const Vec3& from, const Vec3& to) const;
  std::optional<ClosestPoint> closest_point(const Vec3& p, float max_distance) const;

  // Boundary samples on the surface (Akinci et al. 2012) with their volumes
  // V_b = 1 / sum_k W(x_b - x_k); a sample acts on the fluid with mass rho0 * V_b.
  const std::vector<Vec3>& boundary_samples() const { return samples_; }
  const std::vector<float>& boundary_volumes() const { return volumes_; }
  // The samples' grid (cell size h): the samples are stored in its cell order.
  const CellGrid& boundary_grid() const { return *grid_; }
  // The samples as separate coordinate arrays, followed by `kSamplePadding` far-away
  // entries so that vector loads may run past the last sample.
  static constexpr int kSamplePadding = 8;
  const std::vector<float>& sample_x() const { return sample_x_; }
  const std::vector<float>& sample_y() const { return sample_y_; }
  const std::vector<float>& sample_z() const { return sample_z_; }

 private:
  std::string name_;
  bool controllable_ = false;
  ContainerShape shape_;
  Box inner_, outer_;
  std::array<Box, 5> walls_{};
  std::vector<Vec3> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<Vec3> samples_;
  std::vector<float> volumes_;
  std::vector<float> sample_x_, sample_y_, sample_z_;
  std::unique_ptr<EmbreeMesh> embree_;
  std::unique_ptr<CellGrid> grid_;
};

}  // namespace decant
