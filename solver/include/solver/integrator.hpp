// RK4 integrator of the model with its variational equations (forward sensitivities).
//
// STABLE API (additive changes only; used by the NMPC, the NMHE and the firmware):
//
//   Sensitivities<S>  { x_next (6), A = dx+/dx (6x6), B = dx+/du (6x2), P = dx+/dp (6x5) }
//   integrate<kSteps>(model, x, u, p, dt, x_next)         next state only
//   integrate_sens<kSteps>(model, x, u, p, dt, out)       next state and A, B, P in one pass
//   kSteps defaults to kRk4Steps (dims.hpp); u and p are held constant over dt.
//
// How the structure is exploited (the result is exactly classical RK4 with kSteps steps and
// its exact internal derivative, not an approximation of it):
//   * the yaw rates theta', psi' do not depend on the state, so over one interval the yaws are
//     exactly linear in time: theta(tau) = theta0 + tau * omega_t; RK4 integrates this exactly;
//   * the position rates depend on time only through the yaws, so RK4's stages 2 and 3 coincide
//     and each RK4 step is Simpson's rule on mv cos/sin(yaw(tau)); kSteps steps are the
//     composite Simpson rule on 2 kSteps + 1 points;
//   * the sensitivities then need only four quadratures per yaw:
//       I_c = int cos(yaw), I_s = int sin(yaw), J_c = int tau cos(yaw), J_s = int tau sin(yaw),
//     and A = I + 4 entries, B and P follow from the chain rule through d yaw(tau) = tau d omega.
// All loops are fixed-size; structurally zero blocks are never computed.
#pragma once

#include <cmath>

#include "solver/dims.hpp"
#include "solver/model.hpp"

namespace tt::solver {

template <typename S>
struct Sensitivities {
  State<S> x_next;  ///< x(t + dt)                       6
  StateJac<S> A;    ///< d x_next / d x                   6 x 6
  InputJac<S> B;    ///< d x_next / d u                   6 x 2
  ParamJac<S> P;    ///< d x_next / d p                   6 x 5
};

namespace detail {

/// Composite Simpson quadratures of cos/sin(y0 + tau w) over [0, dt] (what RK4 computes here).
template <typename S, int kSteps>
struct YawQuad {
  S Ic{}, Is{}, Jc{}, Js{};
};

template <int kSteps, typename S>
inline void yaw_quadrature(S y0, S w, S dt, YawQuad<S, kSteps>& q) noexcept {
  static_assert(kSteps >= 1, "at least one RK4 step");
  constexpr int kPts = 2 * kSteps + 1;
  const S half = dt / static_cast<S>(2 * kSteps);  // tau spacing h/2
  const S wgt = dt / static_cast<S>(6 * kSteps);   // h/6
  S Ic = S(0);
  S Is = S(0);
  S Jc = S(0);
  S Js = S(0);
  for (int m = 0; m < kPts; ++m) {
    const S cw = (m == 0 || m == kPts - 1) ? S(1) : ((m % 2) == 1 ? S(4) : S(2));
    const S tau = static_cast<S>(m) * half;
    const S ang = y0 + tau * w;
    const S c = std::cos(ang);
    const S s = std::sin(ang);
    Ic += cw * c;
    Is += cw * s;
    Jc += cw * tau * c;
    Js += cw * tau * s;
  }
  q.Ic = wgt * Ic;
  q.Is = wgt * Is;
  q.Jc = wgt * Jc;
  q.Js = wgt * Js;
}

}  // namespace detail

/// Next state only (classical RK4, kSteps steps over dt).
template <int kSteps = kRk4Steps, typename S>
inline void integrate(const Model<S>& model, const State<S>& x, const Input<S>& u,
                      const Params<S>& p, S dt, State<S>& x_next) noexcept {
  YawRates<S> r;
  model.rates(u, p, r);
  detail::YawQuad<S, kSteps> qt;
  detail::YawQuad<S, kSteps> qi;
  detail::yaw_quadrature<kSteps>(x(kTheta), r.omega_t, dt, qt);
  detail::yaw_quadrature<kSteps>(x(kPsi), r.omega_i, dt, qi);
  x_next(kXt) = x(kXt) + r.mv * qt.Ic;
  x_next(kYt) = x(kYt) + r.mv * qt.Is;
  x_next(kTheta) = x(kTheta) + dt * r.omega_t;
  x_next(kXi) = x(kXi) + r.mv * qi.Ic;
  x_next(kYi) = x(kYi) + r.mv * qi.Is;
  x_next(kPsi) = x(kPsi) + dt * r.omega_i;
}

/// Next state and its sensitivities A, B, P in one pass.
template <int kSteps = kRk4Steps, typename S>
inline void integrate_sens(const Model<S>& model, const State<S>& x, const Input<S>& u,
                           const Params<S>& p, S dt, Sensitivities<S>& out) noexcept {
  YawRates<S> r;
  model.rates(u, p, r);
  detail::YawQuad<S, kSteps> qt;
  detail::YawQuad<S, kSteps> qi;
  detail::yaw_quadrature<kSteps>(x(kTheta), r.omega_t, dt, qt);
  detail::yaw_quadrature<kSteps>(x(kPsi), r.omega_i, dt, qi);
  const S mv = r.mv;
  const S v = p(kV);
  const S mu = p(kMu);

  out.x_next(kXt) = x(kXt) + mv * qt.Ic;
  out.x_next(kYt) = x(kYt) + mv * qt.Is;
  out.x_next(kTheta) = x(kTheta) + dt * r.omega_t;
  out.x_next(kXi) = x(kXi) + mv * qi.Ic;
  out.x_next(kYi) = x(kYi) + mv * qi.Is;
  out.x_next(kPsi) = x(kPsi) + dt * r.omega_i;

  // A = I + the four yaw couplings.
  out.A.setIdentity();
  out.A(kXt, kTheta) = -mv * qt.Is;
  out.A(kYt, kTheta) = mv * qt.Ic;
  out.A(kXi, kPsi) = -mv * qi.Is;
  out.A(kYi, kPsi) = mv * qi.Ic;

  // Position rows: d/dz [mv int cos(y0 + tau w)] = -mv (dw/dz) J_s (+ d mv/dz I_c for v, mu).
  const S at_s = -mv * qt.Js;  // multiplies d omega_t/dz in x_t
  const S at_c = mv * qt.Jc;   // ... in y_t
  const S ai_s = -mv * qi.Js;
  const S ai_c = mv * qi.Jc;
  out.B(kXt, kDeltaT) = at_s * r.dwt_du(kDeltaT);
  out.B(kXt, kDeltaI) = S(0);
  out.B(kYt, kDeltaT) = at_c * r.dwt_du(kDeltaT);
  out.B(kYt, kDeltaI) = S(0);
  out.B(kTheta, kDeltaT) = dt * r.dwt_du(kDeltaT);
  out.B(kTheta, kDeltaI) = S(0);
  out.B(kXi, kDeltaT) = ai_s * r.dwi_du(kDeltaT);
  out.B(kXi, kDeltaI) = ai_s * r.dwi_du(kDeltaI);
  out.B(kYi, kDeltaT) = ai_c * r.dwi_du(kDeltaT);
  out.B(kYi, kDeltaI) = ai_c * r.dwi_du(kDeltaI);
  out.B(kPsi, kDeltaT) = dt * r.dwi_du(kDeltaT);
  out.B(kPsi, kDeltaI) = dt * r.dwi_du(kDeltaI);

  // Parameter columns; d mv/dv = mu, d mv/dmu = v, the others enter only through the rates.
  out.P(kXt, kV) = at_s * r.dwt_dp(kV) + mu * qt.Ic;
  out.P(kXt, kMu) = at_s * r.dwt_dp(kMu) + v * qt.Ic;
  out.P(kXt, kKappa) = at_s * r.dwt_dp(kKappa);
  out.P(kXt, kEta) = S(0);
  out.P(kXt, kBeta) = S(0);
  out.P(kYt, kV) = at_c * r.dwt_dp(kV) + mu * qt.Is;
  out.P(kYt, kMu) = at_c * r.dwt_dp(kMu) + v * qt.Is;
  out.P(kYt, kKappa) = at_c * r.dwt_dp(kKappa);
  out.P(kYt, kEta) = S(0);
  out.P(kYt, kBeta) = S(0);
  out.P.row(kTheta) = dt * r.dwt_dp;
  out.P(kXi, kV) = ai_s * r.dwi_dp(kV) + mu * qi.Ic;
  out.P(kXi, kMu) = ai_s * r.dwi_dp(kMu) + v * qi.Ic;
  out.P(kYi, kV) = ai_c * r.dwi_dp(kV) + mu * qi.Is;
  out.P(kYi, kMu) = ai_c * r.dwi_dp(kMu) + v * qi.Is;
  for (int j = kKappa; j < kNp; ++j) {
    out.P(kXi, j) = ai_s * r.dwi_dp(j);
    out.P(kYi, j) = ai_c * r.dwi_dp(j);
  }
  out.P.row(kPsi) = dt * r.dwi_dp;
}

}  // namespace tt::solver
