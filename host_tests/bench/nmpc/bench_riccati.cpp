// Comparison point for the structure-exploitation choice (docs/nmpc.md): one unconstrained
// Riccati factorisation + solve of the same-size LQ problem (N = 15, nx = 6, nu = 2, diagonal
// Q, R, S; A_k with the model's 4 off-identity entries, dense B_k), fixed-size Eigen. A
// box-constrained QP on this structure (interior point as in HPIPM, or an active-set Riccati)
// needs one such factorisation per QP iteration; the condensed active-set QP needs one dense
// Cholesky per working-set change (usually none in feedback).
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include <Eigen/LU>

#include "solver/dims.hpp"

namespace {

using namespace tt::solver;

template <typename S>
struct Lq {
  std::array<StateJac<S>, kN> A;
  std::array<InputJac<S>, kN> B;
  State<S> q, s;
  Input<S> r;
  std::array<State<S>, kN + 1> qv;  // linear terms
  std::array<Input<S>, kN> rv;
};

template <typename S>
Lq<S> make_lq() {
  std::mt19937 rng(1U);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Lq<S> lq;
  for (int k = 0; k < kN; ++k) {
    lq.A[static_cast<std::size_t>(k)].setIdentity();
    lq.A[static_cast<std::size_t>(k)](0, 2) = static_cast<S>(u(rng));
    lq.A[static_cast<std::size_t>(k)](1, 2) = static_cast<S>(u(rng));
    lq.A[static_cast<std::size_t>(k)](3, 5) = static_cast<S>(u(rng));
    lq.A[static_cast<std::size_t>(k)](4, 5) = static_cast<S>(u(rng));
    for (int i = 0; i < kNx; ++i) {
      for (int j = 0; j < kNu; ++j) {
        lq.B[static_cast<std::size_t>(k)](i, j) = static_cast<S>(u(rng));
      }
    }
    lq.rv[static_cast<std::size_t>(k)] = Input<S>::Constant(S(0.1));
  }
  for (int k = 0; k <= kN; ++k) {
    lq.qv[static_cast<std::size_t>(k)] = State<S>::Constant(S(0.1));
  }
  lq.q << S(0.5), S(0.5), S(0), S(0.005), S(0.005), S(0);
  lq.s = S(10) * lq.q;
  lq.r << S(5), S(0.05);
  return lq;
}

// Backward Riccati (factorisation and the linear terms), forward rollout of du.
template <typename S>
void riccati(const Lq<S>& lq, const State<S>& dx0, std::array<Input<S>, kN>& du) {
  std::array<Eigen::Matrix<S, kNu, kNx>, kN> K;
  std::array<Input<S>, kN> kff;
  StateJac<S> P = lq.s.asDiagonal();
  State<S> p = lq.qv[kN];
  for (int k = kN - 1; k >= 0; --k) {
    const auto uk = static_cast<std::size_t>(k);
    const StateJac<S>& A = lq.A[uk];
    const InputJac<S>& B = lq.B[uk];
    const InputJac<S> PB = P * B;
    Eigen::Matrix<S, kNu, kNu> Huu = B.transpose() * PB;
    Huu.diagonal() += lq.r;
    const Eigen::Matrix<S, kNu, kNx> Hux = PB.transpose() * A;
    const Input<S> hu = B.transpose() * p + lq.rv[uk];
    const Eigen::Matrix<S, kNu, kNu> Hinv = Huu.inverse();
    K[uk] = -Hinv * Hux;
    kff[uk] = -Hinv * hu;
    const StateJac<S> AtPA = A.transpose() * P * A;
    P = AtPA + Hux.transpose() * K[uk];
    P.diagonal() += (k == 0 ? State<S>(State<S>::Zero()) : lq.q);
    p = A.transpose() * p + Hux.transpose() * kff[uk] + lq.qv[uk];
  }
  State<S> dx = dx0;
  for (int k = 0; k < kN; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    du[uk] = K[uk] * dx + kff[uk];
    dx = lq.A[uk] * dx + lq.B[uk] * du[uk];
  }
}

template <typename S>
void BM_Riccati(benchmark::State& state) {
  const Lq<S> lq = make_lq<S>();
  State<S> dx0 = State<S>::Constant(S(0.01));
  std::array<Input<S>, kN> du;
  for (auto _ : state) {
    riccati(lq, dx0, du);
    benchmark::DoNotOptimize(du.data());
    benchmark::ClobberMemory();
  }
}

BENCHMARK_TEMPLATE(BM_Riccati, float)->Name("lq_riccati_factor_solve/float");
BENCHMARK_TEMPLATE(BM_Riccati, double)->Name("lq_riccati_factor_solve/double");

}  // namespace
