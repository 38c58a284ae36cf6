// Engine (internal): the one way the solver runs a loop in parallel: TBB blocks of [0, n),
// each index written by exactly one block, so results never depend on the thread count.
// Other TBB loops of the engine go through common/fork_join.hpp too, so that a
// ThreadSanitizer build sees their fork and join.
#pragma once

#include <tbb/blocked_range.h>

#include <cstddef>

#include "common/fork_join.hpp"

namespace decant {

inline constexpr std::size_t kParallelGrain = 256;

// Runs body(begin, end) over blocks of [0, n) in parallel.
template <class F>
void parallel_blocks(std::size_t n, F&& body) {
  fork_join::for_range(tbb::blocked_range<std::size_t>(0, n, kParallelGrain),
                       [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Runs f(i) for every i in [0, n) in parallel.
template <class F>
void parallel_over(std::size_t n, F&& f) {
  parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) f(i);
  });
}

}  // namespace decant
