// Engine: a uniform grid of cubic cells over a box whose points are kept sorted by cell, so
// that a cell's points are one index range. The solver bins its particles in one every
// substep; each container bins its boundary samples in one when it is built.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"

namespace decant {

class CellGrid {
 public:
  // Covers `region` with cells of edge `cell_size`; points outside it count to the nearest
  // border cell. Keeps the memory of earlier fits.
  void fit(const Box& region, float cell_size);

  // Bins the points (x[i], y[i], z[i]), i < n, by a stable counting sort (TBB-parallel, the
  // same result for any thread count): afterwards sorted position k holds point order()[k].
  void sort(const float* x, const float* y, const float* z, std::size_t n);

  const std::vector<std::uint32_t>& order() const { return order_; }
  // Whether the last sort left every point where it was (nothing to permute).
  bool order_is_identity() const { return identity_; }
  // values[order()[k]] for every k: the values in the sorted order.
  template <class T>
  std::vector<T> sorted(const std::vector<T>& values) const {
    std::vector<T> out(order_.size());
    for (std::size_t k = 0; k < order_.size(); ++k) out[k] = values[order_[k]];
    return out;
  }

  // The runs of consecutive sorted points [begin, end) that cover the 27 cells around p:
  // one run per row of three cells along x, empty runs left out. Returns how many (<= 9).
  struct Run {
    std::uint32_t begin, end;
  };
  using Runs = std::array<Run, 9>;
  int runs_near(const Vec3& p, Runs& runs) const {
    const int cx = coord(p.x, origin_.x, nx_), cy = coord(p.y, origin_.y, ny_), cz = coord(p.z, origin_.z, nz_);
    const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx_ - 1);
    int count = 0;
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * ny_ + y) * nx_;
        runs[count] = {cell_start_[row + x0], cell_start_[row + x1 + 1]};
        count += runs[count].begin < runs[count].end;
      }
    return count;
  }

  // Calls f(begin, end) for each run of runs_near(p).
  template <class F>
  void for_each_run(const Vec3& p, F&& f) const {
    Runs runs;
    const int count = runs_near(p, runs);
    for (int r = 0; r < count; ++r) f(runs[r].begin, runs[r].end);
  }

  // Calls f(k) for every sorted point k in the 27 cells around p.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    for_each_run(p, [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t k = begin; k < end; ++k) f(k);
    });
  }

  std::size_t cell_count() const { return static_cast<std::size_t>(nx_) * ny_ * nz_; }

 private:
  int coord(float v, float origin, int n) const {
    return std::clamp(static_cast<int>((v - origin) * inv_cell_), 0, n - 1);
  }
  std::uint32_t cell_of(float x, float y, float z) const {
    return static_cast<std::uint32_t>(
        (static_cast<std::size_t>(coord(z, origin_.z, nz_)) * ny_ + coord(y, origin_.y, ny_)) * nx_ +
        coord(x, origin_.x, nx_));
  }

  Vec3 origin_;
  float inv_cell_ = 1;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_{0, 0};  // cells + 1 entries: cell c is [start[c], start[c+1])
  std::vector<std::uint32_t> cell_fill_;         // next free slot of each cell while sorting
  std::vector<std::uint32_t> block_sums_;        // points in each kParallelGrain cells, while sorting
  std::vector<std::uint32_t> cell_key_;          // cell of each point
  std::vector<std::uint32_t> order_;
  bool identity_ = true;
};

}  // namespace decant
