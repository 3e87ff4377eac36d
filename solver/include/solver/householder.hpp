// In-place Householder triangularisation of a fixed-size matrix (R rows x C columns):
// M <- Q' M with Q orthogonal, so that the first min(R, C) columns become upper triangular.
// Used for the square-root (QR) arrival-cost update of the moving horizon estimator, where the
// last column carries the right-hand side of a stacked least-squares problem.
//
// Fixed sizes only, loops bounded by R and C, no heap, no recursion. Columns whose trailing
// part is already zero are skipped (no reflection), which also makes zero-weight rows harmless.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace tt::solver {

/// Triangularise the first `ncols` columns of M (ncols <= min(R, C)); the transformation is
/// applied to all C columns. Each column's diagonal is made non-negative.
template <typename S, int R, int C>
void householder_triangularize(Eigen::Matrix<S, R, C>& M, int ncols) noexcept {
  const int nc = ncols < (R < C ? R : C) ? ncols : (R < C ? R : C);
  for (int j = 0; j < nc; ++j) {
    // Norm of the trailing column part, scaled to avoid overflow/underflow.
    S scale = S(0);
    for (int i = j; i < R; ++i) {
      const S a = std::abs(M(i, j));
      scale = a > scale ? a : scale;
    }
    if (!(scale > S(0))) {
      continue;  // column already zero below (and on) the diagonal
    }
    S sumsq = S(0);
    for (int i = j; i < R; ++i) {
      const S a = M(i, j) / scale;
      sumsq += a * a;
    }
    const S norm = scale * std::sqrt(sumsq);
    const S x0 = M(j, j);
    const S alpha = x0 > S(0) ? -norm : norm;  // reflect onto -sign(x0) * norm
    // v = x - alpha e1, stored in place in column j (rows j..R-1); beta = 2 / (v'v).
    const S v0 = x0 - alpha;
    M(j, j) = v0;
    const S vtv = v0 * v0 + (sumsq * scale * scale - x0 * x0);
    if (!(vtv > S(0))) {
      M(j, j) = x0;
      continue;
    }
    const S beta = S(2) / vtv;
    for (int c = j + 1; c < C; ++c) {
      S dot = S(0);
      for (int i = j; i < R; ++i) {
        dot += M(i, j) * M(i, c);
      }
      const S f = beta * dot;
      for (int i = j; i < R; ++i) {
        M(i, c) -= f * M(i, j);
      }
    }
    M(j, j) = alpha;
    for (int i = j + 1; i < R; ++i) {
      M(i, j) = S(0);
    }
    // Make the diagonal non-negative (flip the whole row; an orthogonal operation).
    if (alpha < S(0)) {
      for (int c = j; c < C; ++c) {
        M(j, c) = -M(j, c);
      }
    }
  }
}

}  // namespace tt::solver
