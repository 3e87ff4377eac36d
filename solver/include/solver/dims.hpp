// Problem dimensions and horizon constants of the tractor-trailer NMPC (paper Sec. II, III-A).
//
// STABLE API (additive changes only): other components (NMHE, firmware) build on these names.
//
//   states  x = (x_t, y_t, theta, x_i, y_i, psi)   [m, m, rad, m, m, rad]  kNx = 6
//   inputs  u = (delta_t, delta_i)                  [rad, rad]              kNu = 2
//   params  p = (v, mu, kappa, eta, beta)           [m/s, -, -, -, rad]     kNp = 5
//
// Angles counter-clockwise from the x axis, delta_t > 0 turns left, yaws unwrapped.
// Index constants (kXt, ..., kBeta) name the vector components; use them instead of literals.
#pragma once

#include <Eigen/Core>

namespace tt::solver {

// ---- sizes -------------------------------------------------------------------------------
inline constexpr int kNx = 6;  ///< states
inline constexpr int kNu = 2;  ///< inputs
inline constexpr int kNp = 5;  ///< model parameters (held constant over the horizon)

// ---- component indices -------------------------------------------------------------------
inline constexpr int kXt = 0;     ///< tractor rear-axle x [m]
inline constexpr int kYt = 1;     ///< tractor rear-axle y [m]
inline constexpr int kTheta = 2;  ///< tractor yaw [rad]
inline constexpr int kXi = 3;     ///< trailer axle x [m]
inline constexpr int kYi = 4;     ///< trailer axle y [m]
inline constexpr int kPsi = 5;    ///< trailer yaw [rad]

inline constexpr int kDeltaT = 0;  ///< tractor front-wheel steering angle [rad]
inline constexpr int kDeltaI = 1;  ///< trailer steering angle at RJ2 (drawbar-trailer) [rad]

inline constexpr int kV = 0;      ///< longitudinal speed [m/s]
inline constexpr int kMu = 1;     ///< tractor wheel-slip coefficient (0..1]
inline constexpr int kKappa = 2;  ///< tractor side-slip coefficient (0..1]
inline constexpr int kEta = 3;    ///< trailer side-slip coefficient (0..1]
inline constexpr int kBeta = 4;   ///< hitch angle tractor-drawbar at RJ1 [rad]

// ---- horizon (paper: 3 s prediction = control horizon; PAPER-NOTES 12) ---------------------
inline constexpr int kN = 15;                 ///< shooting intervals
inline constexpr double kTs = 0.2;            ///< sample time = shooting interval [s]
inline constexpr double kHorizon = kN * kTs;  ///< 3 s
/// RK4 steps per shooting interval (chosen by measured accuracy, see docs/nmpc.md).
inline constexpr int kRk4Steps = 1;
inline constexpr int kNv = kN * kNu;  ///< condensed QP variables (30)

// ---- fixed-size types --------------------------------------------------------------------
template <typename S>
using State = Eigen::Matrix<S, kNx, 1>;
template <typename S>
using Input = Eigen::Matrix<S, kNu, 1>;
template <typename S>
using Params = Eigen::Matrix<S, kNp, 1>;
template <typename S>
using StateJac = Eigen::Matrix<S, kNx, kNx>;  ///< d(.)/dx   6 x 6
template <typename S>
using InputJac = Eigen::Matrix<S, kNx, kNu>;  ///< d(.)/du   6 x 2
template <typename S>
using ParamJac = Eigen::Matrix<S, kNx, kNp>;  ///< d(.)/dp   6 x 5
template <typename S>
using StateTraj = Eigen::Matrix<S, kNx, kN + 1>;  ///< states at nodes 0..N   6 x (N+1)
template <typename S>
using InputTraj = Eigen::Matrix<S, kNu, kN>;  ///< inputs on intervals 0..N-1   2 x N
template <typename S>
using StateRefs = StateTraj<S>;  ///< state references at nodes 0..N   6 x (N+1)

}  // namespace tt::solver
