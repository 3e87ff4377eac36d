// Dense convex QP with box bounds on the last few variables only:
//
//     min_z  0.5 z' H z + g' z     s.t.  lb <= z.tail<NB>() <= ub
//
// H is NZ x NZ symmetric positive definite (only its lower triangle is read). This is the
// Gauss-Newton step problem of the moving horizon estimator: the condensed variables are
// ordered so that the bounded ones (the slips mu, kappa, eta) come last.
//
// Method (exact, no iteration tolerance):
//   1. In-place Cholesky H = L L' (fixed loops, no pivoting; fails cleanly if H is not SPD).
//   2. With L = [L11 0; L21 L22] and L w = g, minimising over the free head for a given tail
//      leaves  min 0.5 || L22' zb + wb ||^2  over the NB tail variables.
//   3. That small box QP is solved by enumerating all 3^NB activity patterns (free / at lower /
//      at upper): each pattern's candidate is clamped into the box and the lowest objective
//      wins. The true optimum is one of the candidates (its own pattern produces it exactly)
//      and every clamped candidate is feasible, so the argmin is the optimum with no KKT
//      tolerance to tune. For NB = 3 that is 27 solves of at most 3 x 3.
//   4. Back-substitute for the head: L11' za = -wa - L21' zb.
//
// Every loop has a compile-time bound; no heap, no recursion.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "solver/status.hpp"

namespace tt::solver {

template <typename S, int NZ, int NB>
class TailBoxQp {
  static_assert(NB >= 1 && NB <= 4, "enumeration is 3^NB: keep NB small");
  static_assert(NZ > NB, "at least one free variable");

 public:
  static constexpr int kNz = NZ;
  static constexpr int kNb = NB;
  static constexpr int kNa = NZ - NB;  ///< free (unbounded) head
  static constexpr std::size_t kNbU = static_cast<std::size_t>(NB);
  static constexpr int kPatterns = (NB == 1) ? 3 : (NB == 2) ? 9 : (NB == 3) ? 27 : 81;

  using MatH = Eigen::Matrix<S, NZ, NZ>;  // NZ x NZ
  using VecZ = Eigen::Matrix<S, NZ, 1>;   // NZ
  using VecB = Eigen::Matrix<S, NB, 1>;   // NB
  using MatB = Eigen::Matrix<S, NB, NB>;  // NB x NB

  /// Cholesky factorisation of H (lower triangle). Returns false (and keeps no factor) when a
  /// pivot is not positive and finite: the caller reports that as a failed step.
  [[nodiscard]] bool factorize(const MatH& H) noexcept {
    L_ = H;
    factored_ = false;
    for (int j = 0; j < NZ; ++j) {
      const S d = L_(j, j);
      if (!(d > S(0)) || !std::isfinite(d)) {
        return false;
      }
      const S ljj = std::sqrt(d);
      L_(j, j) = ljj;
      const S inv = S(1) / ljj;
      for (int i = j + 1; i < NZ; ++i) {
        L_(i, j) *= inv;
      }
      // Right-looking update of the trailing lower triangle; the inner loop runs down a column.
      for (int k = j + 1; k < NZ; ++k) {
        const S lkj = L_(k, j);
        for (int i = k; i < NZ; ++i) {
          L_(i, k) -= L_(i, j) * lkj;
        }
      }
    }
    factored_ = true;
    return true;
  }

  [[nodiscard]] bool factored() const noexcept { return factored_; }
  /// The lower Cholesky factor (upper triangle holds stale data).
  [[nodiscard]] const MatH& factor() const noexcept { return L_; }

  /// Solve the bounded problem with the current factor. On kOk, z is the minimiser and
  /// *active_pattern (if given) the winning pattern index (0 = all free).
  [[nodiscard]] Status solve(const VecZ& g, const VecB& lb, const VecB& ub, VecZ& z,
                             int* active_pattern = nullptr) const noexcept {
    if (!factored_) {
      return Status::kNotInitialised;
    }
    for (int b = 0; b < NB; ++b) {
      if (!std::isfinite(lb(b)) || !std::isfinite(ub(b)) || !std::isfinite(g(kNa + b))) {
        return Status::kNaN;
      }
      if (lb(b) > ub(b)) {
        return Status::kInfeasible;
      }
    }
    // Forward substitution L w = g.
    VecZ w;
    for (int i = 0; i < NZ; ++i) {
      S acc = g(i);
      for (int k = 0; k < i; ++k) {
        acc -= L_(i, k) * w(k);
      }
      w(i) = acc / L_(i, i);
    }
    // Reduced tail problem: min 0.5 zb' Sb zb + gb' zb with Sb = L22 L22', gb = L22 wb.
    MatB l22;
    VecB wb;
    for (int r = 0; r < NB; ++r) {
      wb(r) = w(kNa + r);
      for (int c = 0; c < NB; ++c) {
        l22(r, c) = (c <= r) ? L_(kNa + r, kNa + c) : S(0);
      }
    }
    const MatB sb = l22 * l22.transpose();
    const VecB gb = l22 * wb;

    VecB best = VecB::Zero();
    S best_obj = S(0);
    int best_pattern = -1;
    for (int pat = 0; pat < kPatterns; ++pat) {
      // Decode the pattern: digit 0 free, 1 at lower, 2 at upper.
      int code[kNbU] = {};
      int rest = pat;
      for (int b = 0; b < NB; ++b) {
        code[b] = rest % 3;
        rest /= 3;
      }
      VecB cand = VecB::Zero();
      for (int b = 0; b < NB; ++b) {
        cand(b) = (code[b] == 1) ? lb(b) : (code[b] == 2) ? ub(b) : S(0);
      }
      // Free subproblem: Sb_FF x_F = -(gb_F + Sb_FX x_X), solved by a tiny Cholesky.
      int idx[kNbU];
      int nf = 0;
      for (int b = 0; b < NB; ++b) {
        if (code[b] == 0) {
          idx[nf] = b;
          ++nf;
        }
      }
      if (nf > 0) {
        MatB a = MatB::Zero();
        VecB rhs = VecB::Zero();
        for (int r = 0; r < nf; ++r) {
          S acc = -gb(idx[r]);
          for (int c = 0; c < NB; ++c) {
            if (code[c] != 0) {
              acc -= sb(idx[r], c) * cand(c);
            }
          }
          rhs(r) = acc;
          for (int c = 0; c < nf; ++c) {
            a(r, c) = sb(idx[r], idx[c]);
          }
        }
        if (!small_chol_solve(a, rhs, nf)) {
          continue;
        }
        for (int r = 0; r < nf; ++r) {
          const int b = idx[r];
          S v = rhs(r);
          v = v < lb(b) ? lb(b) : v;
          v = v > ub(b) ? ub(b) : v;
          cand(b) = v;
        }
      }
      const S obj = S(0.5) * cand.dot(sb * cand) + gb.dot(cand);
      if (!std::isfinite(obj)) {
        continue;
      }
      if (best_pattern < 0 || obj < best_obj) {
        best_obj = obj;
        best = cand;
        best_pattern = pat;
      }
    }
    if (best_pattern < 0) {
      return Status::kNaN;
    }
    // Head: L11' za = -wa - L21' zb (backward substitution).
    for (int b = 0; b < NB; ++b) {
      z(kNa + b) = best(b);
    }
    for (int i = kNa - 1; i >= 0; --i) {
      S acc = -w(i);
      for (int k = i + 1; k < NZ; ++k) {
        acc -= L_(k, i) * z(k);
      }
      z(i) = acc / L_(i, i);
    }
    if (active_pattern != nullptr) {
      *active_pattern = best_pattern;
    }
    return z.allFinite() ? Status::kOk : Status::kNaN;
  }

 private:
  /// Solve the leading n x n block of a (SPD) in place on rhs. Returns false if not SPD.
  static bool small_chol_solve(MatB& a, VecB& rhs, int n) noexcept {
    for (int j = 0; j < n; ++j) {
      S d = a(j, j);
      for (int k = 0; k < j; ++k) {
        d -= a(j, k) * a(j, k);
      }
      if (!(d > S(0))) {
        return false;
      }
      a(j, j) = std::sqrt(d);
      for (int i = j + 1; i < n; ++i) {
        S s = a(i, j);
        for (int k = 0; k < j; ++k) {
          s -= a(i, k) * a(j, k);
        }
        a(i, j) = s / a(j, j);
      }
    }
    for (int i = 0; i < n; ++i) {
      S s = rhs(i);
      for (int k = 0; k < i; ++k) {
        s -= a(i, k) * rhs(k);
      }
      rhs(i) = s / a(i, i);
    }
    for (int i = n - 1; i >= 0; --i) {
      S s = rhs(i);
      for (int k = i + 1; k < n; ++k) {
        s -= a(k, i) * rhs(k);
      }
      rhs(i) = s / a(i, i);
    }
    return true;
  }

  MatH L_ = MatH::Zero();  // NZ x NZ lower Cholesky factor
  bool factored_ = false;
};

}  // namespace tt::solver
