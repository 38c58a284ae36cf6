// Learned models: the Gaussian process's dense linear algebra on TBB: a blocked
// Cholesky factorisation and the inverse from it, bitwise independent of thread count.
#pragma once

#include <Eigen/Core>

namespace decant {

// Factors the symmetric positive-definite matrix whose lower triangle is in `a` into
// L L^T, overwriting the lower triangle with L (the strict upper triangle is left
// undefined). Returns false, with `a` undefined, when the matrix is not positive definite.
bool cholesky_in_place(Eigen::MatrixXd& a);

// Given the Cholesky factor L (lower triangle of `l`), writes the lower triangle of
// (L L^T)^-1 into `inverse` (resized to match; the strict upper triangle is undefined).
void inverse_from_cholesky(const Eigen::MatrixXd& l, Eigen::MatrixXd& inverse);

}  // namespace decant
