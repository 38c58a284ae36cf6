#include "engine/cell_grid.hpp"

#include <atomic>
#include <functional>
#include <numeric>

#include "engine/assert.hpp"
#include "engine/parallel.hpp"

namespace decant {

void CellGrid::fit(const Box& region, float cell_size) {
  DECANT_ASSERT(cell_size > 0, "a grid cell has a positive size");
  origin_ = region.min;
  inv_cell_ = 1.0f / cell_size;
  nx_ = std::max(1, static_cast<int>((region.max.x - region.min.x) * inv_cell_) + 1);
  ny_ = std::max(1, static_cast<int>((region.max.y - region.min.y) * inv_cell_) + 1);
  nz_ = std::max(1, static_cast<int>((region.max.z - region.min.z) * inv_cell_) + 1);
  cell_start_.resize(cell_count() + 1);
  cell_fill_.resize(cell_count());
}

// Counts per cell and slots within a cell are claimed with atomic increments, so threads
// can bin concurrently; the order within each cell is then restored to point order, which
// makes the result that of a serial stable counting sort.
void CellGrid::sort(const float* x, const float* y, const float* z, std::size_t n) {
  DECANT_ASSERT(n < UINT32_MAX, "point indices fit 32 bits");
  const std::size_t cells = cell_count();
  cell_key_.resize(n);
  order_.resize(n);
  parallel_blocks(cells + 1, [&](std::size_t begin, std::size_t end) {
    std::fill(cell_start_.begin() + begin, cell_start_.begin() + end, 0u);
  });
  parallel_over(n, [&](std::size_t i) {
    const std::uint32_t key = cell_of(x[i], y[i], z[i]);
    cell_key_[i] = key;
    std::atomic_ref<std::uint32_t>(cell_start_[key + 1]).fetch_add(1, std::memory_order_relaxed);
  });
  // Inclusive scan of the counts in start[c + 1]: start[c] becomes the first slot of cell c.
  // Blocks of kParallelGrain cells: each block's sum, a serial scan of the sums, then each
  // block's scan from its offset. Exact integer sums, and no task waits on another (so a
  // ThreadSanitizer build needs only the loops' fork and join).
  block_sums_.resize((cells + kParallelGrain - 1) / kParallelGrain);
  std::uint32_t* const count = cell_start_.data() + 1;
  const auto block_end = [&](std::size_t b) { return std::min(cells, (b + 1) * kParallelGrain); };
  parallel_over(block_sums_.size(), [&](std::size_t b) {
    block_sums_[b] = std::accumulate(count + b * kParallelGrain, count + block_end(b), 0u);
  });
  std::exclusive_scan(block_sums_.begin(), block_sums_.end(), block_sums_.begin(), 0u);
  parallel_over(block_sums_.size(), [&](std::size_t b) {
    std::inclusive_scan(count + b * kParallelGrain, count + block_end(b), count + b * kParallelGrain,
                        std::plus<std::uint32_t>(), block_sums_[b]);
  });
  DECANT_ASSERT(cell_start_[cells] == n, "every point is in one cell");
  parallel_blocks(cells, [&](std::size_t begin, std::size_t end) {
    std::copy(cell_start_.begin() + begin, cell_start_.begin() + end, cell_fill_.begin() + begin);
  });
  parallel_over(n, [&](std::size_t i) {
    const std::uint32_t slot =
        std::atomic_ref<std::uint32_t>(cell_fill_[cell_key_[i]]).fetch_add(1, std::memory_order_relaxed);
    order_[slot] = static_cast<std::uint32_t>(i);
  });
  parallel_blocks(cells, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c != end; ++c) {
      // Insertion sort: a cell holds a handful of points.
      std::uint32_t* first = order_.data() + cell_start_[c];
      std::uint32_t* last = order_.data() + cell_start_[c + 1];
      for (std::uint32_t* p = first + (first != last); p < last; ++p)
        for (std::uint32_t* q = p; q > first && q[-1] > q[0]; --q) std::swap(q[-1], q[0]);
    }
  });
  identity_ = fork_join::reduce(
      tbb::blocked_range<std::size_t>(0, n, kParallelGrain), true,
      [&](const tbb::blocked_range<std::size_t>& r, bool same) {
        for (std::size_t k = r.begin(); same && k != r.end(); ++k) same = order_[k] == k;
        return same;
      },
      std::logical_and<>());
}

}  // namespace decant
