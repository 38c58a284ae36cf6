#include "models/dense_cholesky.hpp"

#include <tbb/blocked_range.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <vector>

#include "common/fork_join.hpp"

namespace decant {
namespace {

// Tile edge: large enough for Eigen's matrix kernels to run near peak, small enough to
// give two cores several tiles of the trailing update at n = 500.
constexpr Eigen::Index kTile = 96;

}  // namespace

bool cholesky_in_place(Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  if (n <= 2 * kTile) {
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(a);
    return llt.info() == Eigen::Success;
  }
  const Eigen::Index tiles = (n + kTile - 1) / kTile;
  const auto start = [&](Eigen::Index t) { return t * kTile; };
  const auto size = [&](Eigen::Index t) { return std::min(kTile, n - t * kTile); };
  for (Eigen::Index k = 0; k < tiles; ++k) {
    const Eigen::Index k0 = start(k), kb = size(k);
    auto diagonal = a.block(k0, k0, kb, kb);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(diagonal);
    if (llt.info() != Eigen::Success) return false;
    if (k + 1 == tiles) break;
    // Panel: A21 <- A21 L11^-T, one tile row per task.
    fork_join::for_index(k + 1, tiles, [&](Eigen::Index i) {
      auto panel = a.block(start(i), k0, size(i), kb);
      diagonal.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(panel);
    });
    // Trailing update: A22 <- A22 - A21 A21^T, lower tiles only, one tile per task.
    const Eigen::Index remaining = tiles - k - 1;
    fork_join::for_index(Eigen::Index{0}, remaining * (remaining + 1) / 2, [&](Eigen::Index pair) {
      // Tile (i, j) with j <= i, enumerated row by row.
      Eigen::Index i = 0;
      while ((i + 1) * (i + 2) / 2 <= pair) ++i;
      const Eigen::Index j = pair - i * (i + 1) / 2;
      const Eigen::Index ti = k + 1 + i, tj = k + 1 + j;
      a.block(start(ti), start(tj), size(ti), size(tj)).noalias() -=
          a.block(start(ti), k0, size(ti), kb) * a.block(start(tj), k0, size(tj), kb).transpose();
    });
  }
  return true;
}

void inverse_from_cholesky(const Eigen::MatrixXd& l, Eigen::MatrixXd& inverse) {
  const Eigen::Index n = l.rows();
  inverse.resize(n, n);
  const Eigen::Index tiles = (n + kTile - 1) / kTile;
  // Column tile c of K^-1 below the diagonal only needs the trailing factor S = L[c0:, c0:]:
  // rows c0.. of K^-1 e_j are S^-T S^-1 e_(j-c0). Tiles are independent.
  fork_join::for_index(Eigen::Index{0}, tiles, [&](Eigen::Index c) {
    const Eigen::Index c0 = c * kTile, width = std::min(kTile, n - c0), m = n - c0;
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(m, width);
    x.topRows(width).setIdentity();
    const auto trailing = l.bottomRightCorner(m, m);
    trailing.triangularView<Eigen::Lower>().solveInPlace(x);
    trailing.triangularView<Eigen::Lower>().transpose().solveInPlace(x);
    inverse.block(c0, c0, m, width) = x;
  });
}

}  // namespace decant
