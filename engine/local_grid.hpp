// Engine: a uniform grid of cell size h over a fixed box, for static point sets such as
// a container's boundary samples in its own frame. Points are stored ordered by cell.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"

namespace decant {

class LocalGrid {
 public:
  LocalGrid(const Box& region, float cell_size) : region_(region) {
    inv_cell_ = 1.0f / cell_size;
    nx_ = std::max(1, static_cast<int>((region.max.x - region.min.x) * inv_cell_) + 1);
    ny_ = std::max(1, static_cast<int>((region.max.y - region.min.y) * inv_cell_) + 1);
    nz_ = std::max(1, static_cast<int>((region.max.z - region.min.z) * inv_cell_) + 1);
  }

  // Buckets the points; after `reorder`, the points of cell c are [start[c], start[c+1]).
  void build(const std::vector<Vec3>& points) {
    cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_ + 1, 0);
    cell_of_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of_[i] = cell_index(points[i]);
      ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    order_.resize(points.size());
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  template <class T>
  std::vector<T> reorder(const std::vector<T>& values) const {
    std::vector<T> out(values.size());
    for (std::size_t k = 0; k < order_.size(); ++k) out[k] = values[order_[k]];
    return out;
  }

  // Calls f(begin, end) for each run of consecutive ordered points that covers the 27
  // cells around p (one run per row of three cells).
  template <class F>
  void for_each_run(const Vec3& p, F&& f) const {
    const int cx = coord(p.x - region_.min.x, nx_), cy = coord(p.y - region_.min.y, ny_),
              cz = coord(p.z - region_.min.z, nz_);
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * ny_ + y) * nx_;
        const std::uint32_t begin = cell_start_[row + std::max(cx - 1, 0)];
        const std::uint32_t end = cell_start_[row + std::min(cx + 1, nx_ - 1) + 1];
        if (begin < end) f(begin, end);
      }
  }

  // Calls f(index) for every point (of the ordered set) in the 27 cells around p.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    for_each_run(p, [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t k = begin; k < end; ++k) f(k);
    });
  }

  const Box& region() const { return region_; }

 private:
  int coord(float offset, int n) const {
    return std::clamp(static_cast<int>(offset * inv_cell_), 0, n - 1);
  }
  std::uint32_t cell_index(const Vec3& p) const {
    return static_cast<std::uint32_t>(
        (static_cast<std::size_t>(coord(p.z - region_.min.z, nz_)) * ny_ + coord(p.y - region_.min.y, ny_)) * nx_ +
        coord(p.x - region_.min.x, nx_));
  }

  Box region_;
  float inv_cell_ = 1;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_of_, order_;
};

}  // namespace decant
