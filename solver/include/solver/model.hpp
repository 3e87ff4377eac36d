// Kinematic tractor-trailer model of the paper's eq. (1), with hand-derived Jacobians with
// respect to the states, the inputs and all five parameters.
//
// STABLE API (additive changes only; used by the NMPC, the NMHE and the firmware):
//
//   Geometry      {L_t = 1.4, L_i = 1.3, l = 1.1} [m] (paper Sec. II)
//   ModelVariant  kPaperEq1 (default, eq. (1) as printed: "+" on the l-term)
//                 kDerived  (first-principles sign: "-" on the l-term, see docs/nmpc.md)
//   l_term_sign(variant)  the one named constant for that sign (+1 / -1)
//   Model<S>      rhs(x, u, p)            -> xdot
//                 jacobians(x, u, p, ...) -> xdot, Ac = df/dx (6x6), Bc = df/du (6x2),
//                                            Pc = df/dp (6x5)
//                 rates(u, p)             -> yaw rates and their derivatives (the sparse core
//                                            the integrator exploits)
//
// Model (mv = mu v, a = eta delta_i + beta, T = tan(kappa delta_t), sigma = l_term_sign):
//   x_t' = mv cos(theta)          y_t' = mv sin(theta)        theta' = mv T / L_t
//   x_i' = mv cos(psi)            y_i' = mv sin(psi)
//   psi' = (mv / L_i) (sin a + sigma (l / L_t) T cos a)
// Structure: the positions depend on the state only through the yaw angles; the yaw rates
// depend only on inputs and parameters (not on the state). Ac has 4 non-zeros.
#pragma once

#include <cmath>
#include <cstdint>

#include "solver/dims.hpp"

namespace tt::solver {

/// Vehicle geometry [m] (paper Sec. II).
struct Geometry {
  double L_t = 1.4;  ///< tractor wheelbase (front axle to rear axle)
  double L_i = 1.3;  ///< RJ2 to the trailer axle
  double l = 1.1;    ///< RJ1 to RJ2 (paper); the hitch offset in the derived reading
};

enum class ModelVariant : std::uint8_t {
  kPaperEq1 = 0,  ///< eq. (1) as printed (default controller/estimator model)
  kDerived,       ///< l-term sign from the geometry (off-axle hitch behind the rear axle)
};

/// Sign of the l-term in the trailer yaw rate: +1 as printed in eq. (1), -1 derived.
inline constexpr double kLTermSignPaperEq1 = +1.0;
inline constexpr double kLTermSignDerived = -1.0;
[[nodiscard]] constexpr double l_term_sign(ModelVariant v) noexcept {
  return v == ModelVariant::kDerived ? kLTermSignDerived : kLTermSignPaperEq1;
}

/// Yaw rates and their (only non-zero) derivatives with respect to u and p.
template <typename S>
struct YawRates {
  S omega_t{};   ///< theta' [rad/s]
  S omega_i{};   ///< psi'   [rad/s]
  S mv{};        ///< mu * v [m/s] (position speed)
  Eigen::Matrix<S, 1, kNu> dwt_du;  ///< d theta'/du  (d/d delta_i = 0)
  Eigen::Matrix<S, 1, kNp> dwt_dp;  ///< d theta'/dp  (d/d eta = d/d beta = 0)
  Eigen::Matrix<S, 1, kNu> dwi_du;  ///< d psi'/du
  Eigen::Matrix<S, 1, kNp> dwi_dp;  ///< d psi'/dp
};

template <typename S>
class Model {
 public:
  Model() noexcept { configure(Geometry{}, ModelVariant::kPaperEq1); }
  explicit Model(const Geometry& g, ModelVariant variant = ModelVariant::kPaperEq1) noexcept {
    configure(g, variant);
  }

  void configure(const Geometry& g, ModelVariant variant) noexcept {
    geometry_ = g;
    variant_ = variant;
    inv_lt_ = static_cast<S>(1.0 / g.L_t);
    inv_li_ = static_cast<S>(1.0 / g.L_i);
    c_l_ = static_cast<S>(l_term_sign(variant) * g.l / g.L_t);
  }
  [[nodiscard]] const Geometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] ModelVariant variant() const noexcept { return variant_; }

  /// Yaw rates and derivatives (state independent).
  void rates(const Input<S>& u, const Params<S>& p, YawRates<S>& r) const noexcept {
    const S v = p(kV);
    const S mu = p(kMu);
    const S kappa = p(kKappa);
    const S eta = p(kEta);
    const S dt = u(kDeltaT);
    const S di = u(kDeltaI);
    const S mv = mu * v;
    const S T = std::tan(kappa * dt);
    const S sec2 = S(1) + T * T;
    const S a = eta * di + p(kBeta);
    const S sa = std::sin(a);
    const S ca = std::cos(a);
    const S g = sa + c_l_ * T * ca;       // psi' = mv g / L_i
    const S dg_da = ca - c_l_ * T * sa;   // dg/da
    const S dg_dk = c_l_ * ca * sec2;     // dg/d(kappa delta_t)
    r.mv = mv;
    r.omega_t = mv * T * inv_lt_;
    r.omega_i = mv * g * inv_li_;
    const S wt_k = mv * sec2 * inv_lt_;  // d theta'/d(kappa delta_t)
    r.dwt_du(kDeltaT) = wt_k * kappa;
    r.dwt_du(kDeltaI) = S(0);
    r.dwt_dp(kV) = mu * T * inv_lt_;
    r.dwt_dp(kMu) = v * T * inv_lt_;
    r.dwt_dp(kKappa) = wt_k * dt;
    r.dwt_dp(kEta) = S(0);
    r.dwt_dp(kBeta) = S(0);
    const S mvl = mv * inv_li_;
    r.dwi_du(kDeltaT) = mvl * dg_dk * kappa;
    r.dwi_du(kDeltaI) = mvl * dg_da * eta;
    r.dwi_dp(kV) = mu * g * inv_li_;
    r.dwi_dp(kMu) = v * g * inv_li_;
    r.dwi_dp(kKappa) = mvl * dg_dk * dt;
    r.dwi_dp(kEta) = mvl * dg_da * di;
    r.dwi_dp(kBeta) = mvl * dg_da;
  }

  /// Right-hand side f(x, u, p).
  void rhs(const State<S>& x, const Input<S>& u, const Params<S>& p, State<S>& xdot) const noexcept {
    const S v = p(kV);
    const S mu = p(kMu);
    const S mv = mu * v;
    const S T = std::tan(p(kKappa) * u(kDeltaT));
    const S a = p(kEta) * u(kDeltaI) + p(kBeta);
    xdot(kXt) = mv * std::cos(x(kTheta));
    xdot(kYt) = mv * std::sin(x(kTheta));
    xdot(kTheta) = mv * T * inv_lt_;
    xdot(kXi) = mv * std::cos(x(kPsi));
    xdot(kYi) = mv * std::sin(x(kPsi));
    xdot(kPsi) = mv * inv_li_ * (std::sin(a) + c_l_ * T * std::cos(a));
  }

  /// f and its dense Jacobians (convenience for the estimator and tests).
  void jacobians(const State<S>& x, const Input<S>& u, const Params<S>& p, State<S>& xdot,
                 StateJac<S>& Ac, InputJac<S>& Bc, ParamJac<S>& Pc) const noexcept {
    YawRates<S> r;
    rates(u, p, r);
    const S v = p(kV);
    const S mu = p(kMu);
    const S ct = std::cos(x(kTheta));
    const S st = std::sin(x(kTheta));
    const S ci = std::cos(x(kPsi));
    const S si = std::sin(x(kPsi));
    xdot << r.mv * ct, r.mv * st, r.omega_t, r.mv * ci, r.mv * si, r.omega_i;
    Ac.setZero();
    Ac(kXt, kTheta) = -r.mv * st;
    Ac(kYt, kTheta) = r.mv * ct;
    Ac(kXi, kPsi) = -r.mv * si;
    Ac(kYi, kPsi) = r.mv * ci;
    Bc.setZero();
    Bc.row(kTheta) = r.dwt_du;
    Bc.row(kPsi) = r.dwi_du;
    Pc.setZero();
    Pc(kXt, kV) = mu * ct;
    Pc(kXt, kMu) = v * ct;
    Pc(kYt, kV) = mu * st;
    Pc(kYt, kMu) = v * st;
    Pc(kXi, kV) = mu * ci;
    Pc(kXi, kMu) = v * ci;
    Pc(kYi, kV) = mu * si;
    Pc(kYi, kMu) = v * si;
    Pc.row(kTheta) = r.dwt_dp;
    Pc.row(kPsi) = r.dwi_dp;
  }

 private:
  Geometry geometry_{};
  ModelVariant variant_ = ModelVariant::kPaperEq1;
  S inv_lt_{};  // 1 / L_t
  S inv_li_{};  // 1 / L_i
  S c_l_{};     // sigma * l / L_t
};

}  // namespace tt::solver
