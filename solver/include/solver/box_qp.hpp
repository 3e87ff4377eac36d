// Dense box-constrained QP, fixed size n:
//
//     minimise 0.5 z' H z + g' z   subject to   lb <= z <= ub          (H symmetric pos. def.)
//
// Primal active-set method (working set = variables fixed at a bound), warm-started with a
// working set and a feasible point. Every iterate is feasible (the ratio test never steps past
// a bound, and a variable entering the working set is set exactly to its bound), so the
// returned z satisfies the bounds even when the iteration cap is hit (status kMaxIter).
// Each iteration factorises the free block H_FF (Cholesky, loops bounded by n) and solves for
// the Newton step on the free variables. The factorisation of the initial working set can be
// done ahead of time (factorise(), e.g. in an RTI preparation phase): solve() then reuses it.
//
// Optimality measure: the natural residual ||z - clamp(z - (H z + g), lb, ub)||_inf (zero
// exactly at the KKT point of the box QP).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "solver/status.hpp"

namespace tt::solver {

template <typename S, int kN>
class BoxQp {
 public:
  using Mat = Eigen::Matrix<S, kN, kN>;
  using Vec = Eigen::Matrix<S, kN, 1>;
  /// Per-variable state of the working set.
  enum class Bound : std::uint8_t { kFree = 0, kLower, kUpper };
  using WorkingSet = std::array<Bound, static_cast<std::size_t>(kN)>;

  struct Result {
    Status status = Status::kNotInitialised;
    int iterations = 0;      ///< factorisations/solves performed in solve() (the prepared one counts)
    S kkt_residual{};        ///< natural residual at the returned z
    int active = 0;          ///< size of the final working set
  };

  /// Factorise H_FF for the given working set (may be called ahead of solve()).
  /// Returns kNaN if H_FF is not positive definite / not finite.
  [[nodiscard]] Status factorise(const Mat& H, const WorkingSet& ws) noexcept;

  /// Solve from the feasible start z (variables in ws must sit at their bound; others inside).
  /// z and ws are updated in place. max_iter >= 1. tol: multiplier/step tolerance.
  [[nodiscard]] Result solve(const Mat& H, const Vec& g, const Vec& lb, const Vec& ub, Vec& z,
                             WorkingSet& ws, int max_iter, S tol) noexcept;

  /// Natural KKT residual of z for the QP (H, g, lb, ub).
  [[nodiscard]] static S kkt_residual(const Mat& H, const Vec& g, const Vec& lb, const Vec& ub,
                                      const Vec& z) noexcept;

 private:
  // Solve L L' y = rhs on the free set (compressed indices).
  void solve_free(const Vec& rhs, Vec& y) const noexcept;

  Mat L_;                                 // n x n, lower Cholesky factor of H_FF (top-left nf x nf)
  std::array<int, static_cast<std::size_t>(kN)> free_idx_{};       // compressed index -> variable
  int nf_ = 0;                            // number of free variables
  bool factorised_ = false;
  WorkingSet factorised_ws_{};            // working set the factor belongs to
};

// ---- implementation ------------------------------------------------------------------------

template <typename S, int kN>
Status BoxQp<S, kN>::factorise(const Mat& H, const WorkingSet& ws) noexcept {
  factorised_ = false;
  nf_ = 0;
  for (int i = 0; i < kN; ++i) {
    if (ws[static_cast<std::size_t>(i)] == Bound::kFree) {
      free_idx_[static_cast<std::size_t>(nf_)] = i;
      ++nf_;
    }
  }
  // Upper factor U (= L') column by column, so every inner product runs over contiguous memory.
  for (int j = 0; j < kN; ++j) {
    if (j >= nf_) {
      break;
    }
    const int fj = free_idx_[static_cast<std::size_t>(j)];
    for (int i = 0; i < kN; ++i) {
      if (i >= j) {
        break;
      }
      const int fi = free_idx_[static_cast<std::size_t>(i)];
      const S dot = L_.col(i).head(i).dot(L_.col(j).head(i));
      L_(i, j) = (H(fi, fj) - dot) / L_(i, i);
    }
    const S d = H(fj, fj) - L_.col(j).head(j).squaredNorm();
    if (!(d > S(0)) || !(d < std::numeric_limits<S>::infinity())) {
      return Status::kNaN;  // not positive definite or not finite
    }
    L_(j, j) = std::sqrt(d);
  }
  factorised_ = true;
  factorised_ws_ = ws;
  return Status::kOk;
}

template <typename S, int kN>
void BoxQp<S, kN>::solve_free(const Vec& rhs, Vec& y) const noexcept {
  // U' w = rhs (forward), then U y = w (backward, column axpy), compressed indices.
  for (int i = 0; i < kN; ++i) {
    if (i >= nf_) {
      break;
    }
    y(i) = (rhs(i) - L_.col(i).head(i).dot(y.head(i))) / L_(i, i);
  }
  for (int i = kN - 1; i >= 0; --i) {
    if (i >= nf_) {
      continue;
    }
    y(i) /= L_(i, i);
    y.head(i) -= y(i) * L_.col(i).head(i);
  }
}

template <typename S, int kN>
S BoxQp<S, kN>::kkt_residual(const Mat& H, const Vec& g, const Vec& lb, const Vec& ub,
                             const Vec& z) noexcept {
  Vec q;
  q.noalias() = H * z;
  q += g;
  S r = S(0);
  for (int i = 0; i < kN; ++i) {
    const S t = std::min(std::max(z(i) - q(i), lb(i)), ub(i));
    r = std::max(r, std::abs(z(i) - t));
  }
  return r;
}

template <typename S, int kN>
typename BoxQp<S, kN>::Result BoxQp<S, kN>::solve(const Mat& H, const Vec& g, const Vec& lb,
                                                  const Vec& ub, Vec& z, WorkingSet& ws,
                                                  int max_iter, S tol) noexcept {
  Result res;
  // Feasible start: clamp, and put working-set variables exactly on their bound.
  for (int i = 0; i < kN; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (ws[ui] == Bound::kLower) {
      z(i) = lb(i);
    } else if (ws[ui] == Bound::kUpper) {
      z(i) = ub(i);
    } else {
      z(i) = std::min(std::max(z(i), lb(i)), ub(i));
    }
  }
  bool need_factor = !factorised_ || factorised_ws_ != ws;
  bool full_step = false;  // last step was a full Newton step: free gradient is zero
  Vec q;                   // gradient H z + g
  q.noalias() = H * z;
  q += g;
  Vec rhs;
  Vec step;
  rhs.setZero();
  step.setZero();
  res.status = Status::kMaxIter;
  const int cap = max_iter < 1 ? 1 : (max_iter > 4 * kN ? 4 * kN : max_iter);
  int solves = 0;
  for (int pass = 0; pass < 8 * kN; ++pass) {  // bound: each pass is a solve or a release
    bool zero_step = full_step;
    if (!full_step) {
      if (solves >= cap) {
        break;  // cap hit: z is feasible
      }
      if (need_factor) {
        if (factorise(H, ws) != Status::kOk) {
          res.status = Status::kNaN;
          break;
        }
        need_factor = false;
      }
      for (int k = 0; k < kN; ++k) {
        if (k >= nf_) {
          break;
        }
        rhs(k) = -q(free_idx_[static_cast<std::size_t>(k)]);
      }
      solve_free(rhs, step);
      ++solves;
      S pmax = S(0);
      for (int k = 0; k < kN; ++k) {
        if (k >= nf_) {
          break;
        }
        pmax = std::max(pmax, std::abs(step(k)));
      }
      if (!(pmax < std::numeric_limits<S>::infinity())) {
        res.status = Status::kNaN;
        break;
      }
      zero_step = pmax <= tol;
    }
    full_step = false;
    if (zero_step) {
      // Stationary on the working set: check the multipliers of the fixed variables.
      int worst = -1;
      S worst_viol = tol;
      for (int i = 0; i < kN; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        S viol = S(0);
        if (ws[ui] == Bound::kLower) {
          viol = -q(i);  // multiplier q_i must be >= 0 at a lower bound
        } else if (ws[ui] == Bound::kUpper) {
          viol = q(i);   // and <= 0 at an upper bound
        }
        if (viol > worst_viol) {
          worst_viol = viol;
          worst = i;
        }
      }
      if (worst < 0) {
        res.status = Status::kOk;
        break;
      }
      ws[static_cast<std::size_t>(worst)] = Bound::kFree;
      need_factor = true;
      continue;
    }
    // Ratio test along the Newton step on the free variables.
    S alpha = S(1);
    int block = -1;
    Bound block_side = Bound::kFree;
    for (int k = 0; k < kN; ++k) {
      if (k >= nf_) {
        break;
      }
      const int i = free_idx_[static_cast<std::size_t>(k)];
      const S pk = step(k);
      if (pk > S(0)) {
        const S t = (ub(i) - z(i)) / pk;
        if (t < alpha) {
          alpha = t;
          block = i;
          block_side = Bound::kUpper;
        }
      } else if (pk < S(0)) {
        const S t = (lb(i) - z(i)) / pk;
        if (t < alpha) {
          alpha = t;
          block = i;
          block_side = Bound::kLower;
        }
      }
    }
    alpha = std::max(alpha, S(0));
    for (int k = 0; k < kN; ++k) {
      if (k >= nf_) {
        break;
      }
      const int i = free_idx_[static_cast<std::size_t>(k)];
      z(i) = std::min(std::max(z(i) + alpha * step(k), lb(i)), ub(i));
    }
    if (block >= 0) {
      z(block) = block_side == Bound::kLower ? lb(block) : ub(block);
      ws[static_cast<std::size_t>(block)] = block_side;
      need_factor = true;
    } else {
      full_step = true;
    }
    q.noalias() = H * z;
    q += g;
  }
  res.iterations = solves;
  int active = 0;
  for (int i = 0; i < kN; ++i) {
    active += ws[static_cast<std::size_t>(i)] != Bound::kFree ? 1 : 0;
  }
  res.active = active;
  res.kkt_residual = kkt_residual(H, g, lb, ub, z);
  return res;
}

}  // namespace tt::solver
