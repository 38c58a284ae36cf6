#include "engine/container.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "engine/cell_grid.hpp"
#include "engine/embree_mesh.hpp"
#include "engine/kernels.hpp"

namespace decant {
namespace {

struct Quad {
  std::array<std::uint32_t, 4> v;
  Vec3 normal;
};

// Samples the rectangle on a lattice whose step is at most `spacing`, edges included.
void sample_rectangle(const Rectangle& r, float spacing, std::vector<Vec3>& out) {
  const int nu = std::max(1, static_cast<int>(std::ceil(length(r.u) / spacing - 1e-4f)));
  const int nv = std::max(1, static_cast<int>(std::ceil(length(r.v) / spacing - 1e-4f)));
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j)
      out.push_back(r.corner + r.u * (static_cast<float>(i) / nu) + r.v * (static_cast<float>(j) / nv));
}

}  // namespace

ContainerGeometry::ContainerGeometry(const ContainerDef& def, float sample_spacing,
                                     float smoothing_radius)
    : name_(def.name),
      controllable_(def.controllable),
      shape_(def.shape()),
      inner_(shape_.cavity()),
      outer_(shape_.outer_box()),
      walls_(shape_.walls()) {
  // Corner coordinates: a, b the cavity's half sizes, A, B the outer ones, H the height.
  const float a = inner_.max.x, b = inner_.max.y, H = inner_.max.z;
  const float t = shape_.wall_thickness, A = outer_.max.x, B = outer_.max.y;

  vertices_ = {{-A, -B, -t}, {A, -B, -t}, {A, B, -t}, {-A, B, -t},  // outer bottom 0-3
               {-A, -B, H},  {A, -B, H},  {A, B, H},  {-A, B, H},   // outer top 4-7
               {-a, -b, H},  {a, -b, H},  {a, b, H},  {-a, b, H},   // inner top 8-11
               {-a, -b, 0},  {a, -b, 0},  {a, b, 0},  {-a, b, 0}};  // inner floor 12-15
  const std::array<Quad, 14> quads{{
      {{0, 1, 2, 3}, {0, 0, -1}},     // outer bottom
      {{0, 3, 7, 4}, {-1, 0, 0}},     // outer -x
      {{1, 2, 6, 5}, {1, 0, 0}},      // outer +x
      {{0, 1, 5, 4}, {0, -1, 0}},     // outer -y
      {{3, 2, 6, 7}, {0, 1, 0}},      // outer +y
      {{4, 8, 11, 7}, {0, 0, 1}},     // rim -x
      {{5, 6, 10, 9}, {0, 0, 1}},     // rim +x
      {{4, 5, 9, 8}, {0, 0, 1}},      // rim -y
      {{7, 11, 10, 6}, {0, 0, 1}},    // rim +y
      {{12, 15, 11, 8}, {1, 0, 0}},   // inner -x wall, facing the cavity
      {{13, 14, 10, 9}, {-1, 0, 0}},  // inner +x wall
      {{12, 13, 9, 8}, {0, 1, 0}},    // inner -y wall
      {{15, 14, 10, 11}, {0, -1, 0}}, // inner +y wall
      {{12, 13, 14, 15}, {0, 0, 1}},  // inner floor
  }};
  std::vector<Vec3> normals;
  for (const Quad& q : quads) {
    for (const auto& tri : {Triangle{{q.v[0], q.v[1], q.v[2]}}, Triangle{{q.v[0], q.v[2], q.v[3]}}}) {
      Triangle oriented = tri;
      const Vec3 n = cross(vertices_[tri.v[1]] - vertices_[tri.v[0]], vertices_[tri.v[2]] - vertices_[tri.v[0]]);
      if (dot(n, q.normal) < 0) std::swap(oriented.v[1], oriented.v[2]);
      triangles_.push_back(oriented);
      normals.push_back(q.normal);
    }
  }
  embree_ = std::make_unique<EmbreeMesh>(vertices_, triangles_, normals);

  // Boundary samples: every face of the solid, rim as four strips; shared edges once.
  std::vector<Vec3> raw;
  for (const Rectangle& r : shape_.surface()) sample_rectangle(r, sample_spacing, raw);
  const float quantum = sample_spacing * 1e-3f;
  std::set<std::tuple<long, long, long>> seen;
  for (const Vec3& p : raw) {
    const auto key = std::make_tuple(std::lround(p.x / quantum), std::lround(p.y / quantum),
                                     std::lround(p.z / quantum));
    if (seen.insert(key).second) samples_.push_back(p);
  }

  // Store the samples in grid-cell order (padded for vector loads), then give each its
  // volume 1 / sum_k W(x_b - x_k).
  grid_ = std::make_unique<CellGrid>();
  grid_->fit(outer_.expanded(smoothing_radius), smoothing_radius);
  auto split_coordinates = [&] {
    sample_x_.clear();
    sample_y_.clear();
    sample_z_.clear();
    for (const Vec3& p : samples_) {
      sample_x_.push_back(p.x);
      sample_y_.push_back(p.y);
      sample_z_.push_back(p.z);
    }
    for (int k = 0; k < kSamplePadding; ++k)
      for (auto* v : {&sample_x_, &sample_y_, &sample_z_}) v->push_back(1e10f);
  };
  split_coordinates();
  grid_->sort(sample_x_.data(), sample_y_.data(), sample_z_.data(), samples_.size());
  samples_ = grid_->sorted(samples_);
  split_coordinates();
  grid_->sort(sample_x_.data(), sample_y_.data(), sample_z_.data(), samples_.size());
  const Kernels kernels(smoothing_radius);
  volumes_.resize(samples_.size());
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    float sum = 0;
    grid_->for_each_near(samples_[i], [&](std::uint32_t k) {
      sum += kernels.poly6(length_squared(samples_[i] - samples_[k]));
    });
    volumes_[i] = 1.0f / sum;
  }
}

ContainerGeometry::~ContainerGeometry() = default;
ContainerGeometry::ContainerGeometry(ContainerGeometry&&) noexcept = default;
ContainerGeometry& ContainerGeometry::operator=(ContainerGeometry&&) noexcept = default;

bool ContainerGeometry::inside_solid(const Vec3& local) const {
  for (const Box& w : walls_)
    if (w.contains(local)) return true;
  return false;
}

std::optional<SurfaceHit> ContainerGeometry::first_hit(const Vec3& from, const Vec3& to) const {
  return embree_->first_hit(from, to);
}

std::optional<ClosestPoint> ContainerGeometry::closest_point(const Vec3& p, float max_distance) const {
  return embree_->closest_point(p, max_distance);
}

}  // namespace decant
