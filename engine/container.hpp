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

  // Boundary samples (after Akinci et al. 2012, who sample the surface): behind each face
  // the fluid's seeding lattice continued into the solid, in as many layers of one spacing
  // as reach within the kernel support of a particle on the face, at depths (k + 1/2)
  // spacing. Each has the mass of the fluid its cell would hold, relative to a particle's
  // (1 for a cell of one spacing cubed). A particle on the lattice half a spacing from a
  // face then has exactly the kernel sum of a particle inside the fluid: the rest state is
  // the lattice up to the walls, and a container holds its volume.
  const std::vector<Vec3>& boundary_samples() const { return samples_; }
  const std::vector<float>& boundary_masses() const { return masses_; }
  // The outward normal of each sample's face: a wall pushes the water along it only.
  const std::vector<Vec3>& boundary_normals() const { return normals_; }
  // A particle sees the samples of a face only from the fluid's side of it and over it (so
  // the layers behind one side of a thin wall do not act through it on the other, and the
  // layers of two faces meeting at an edge are not counted twice): the bit of every face
  // seen from the local point p, over faces() of the shape.
  std::uint32_t faces_seen_from(const Vec3& local) const;
  // The samples' grid (cell size h): the samples are stored in its cell order.
  const CellGrid& boundary_grid() const { return *grid_; }
  // The samples as separate coordinate arrays, followed by `kSamplePadding` far-away
  // entries so that vector loads may run past the last sample.
  static constexpr int kSamplePadding = 8;
  const std::vector<float>& sample_x() const { return sample_x_; }
  const std::vector<float>& sample_y() const { return sample_y_; }
  const std::vector<float>& sample_z() const { return sample_z_; }
  const std::vector<std::uint32_t>& sample_face_bit() const { return sample_face_bit_; }  // 0 for the padding

 private:
  std::string name_;
  bool controllable_ = false;
  ContainerShape shape_;
  Box inner_, outer_;
  std::array<Box, 5> walls_{};
  std::vector<Vec3> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<Vec3> samples_;
  std::vector<float> masses_;
  std::vector<Vec3> normals_;
  std::vector<float> sample_x_, sample_y_, sample_z_;
  std::vector<std::uint32_t> sample_face_bit_;
  std::array<SolidFace, 14> faces_{};
  std::array<std::uint32_t, 14> group_bits_{};
  std::unique_ptr<EmbreeMesh> embree_;
  std::unique_ptr<CellGrid> grid_;
};

}  // namespace decant
