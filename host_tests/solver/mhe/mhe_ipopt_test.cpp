// Oracle: the MHE window problem solved by Ipopt (host only). The objective is written here
// independently of the estimator's condensed Gauss-Newton code (plain re-simulation with the
// shared RK4, central-difference gradient), the slips are Ipopt variable bounds. With the
// Gauss-Newton loop iterated to convergence (Mhe::refine) the solution must agree with Ipopt's
// to 1e-5 in every component, on seeded random windows of the paper's course.
#include <gtest/gtest.h>

#include <IpStdCInterface.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "run_helpers.hpp"

namespace {

using namespace tt::test::mhe_truth;
using tt::solver::Status;
constexpr int kN = tt::solver::mhe::kHorizon;
using MheD = sv::Mhe<double, kN>;
constexpr int kNz = MheD::kNz;

struct Problem {
  MheD::Window win;
  sv::MheSettings<double> st;
  sv::Model<double> model;
};

// z = (u_0 .. u_{N-1}, s0) as in the estimator.
double objective(const Problem& pb, const double* z) {
  const auto& w = pb.win;
  const auto& st = pb.st;
  sv::MheVec<double> s0;
  for (int i = 0; i < tt::solver::mhe::kNs; ++i) {
    s0(i) = z[2 * kN + i];
  }
  const sv::MheVec<double> ra = w.P * (s0 - w.s_bar);
  double c = ra.squaredNorm();
  const sv::Params<double> p = tt::solver::mhe::params_of(s0);
  sv::State<double> x = s0.head<6>();
  for (int k = 0; k <= kN; ++k) {
    if (k > 0) {
      sv::Input<double> u;
      u << z[2 * (k - 1)], z[2 * (k - 1) + 1];
      sv::State<double> xn;
      sv::Input<double> ub = u;  // the optional steering bias b_t drives the model too
      if (st.estimate_steer_bias) {
        ub(0) += s0(tt::solver::mhe::kSBiasT);
      }
      sv::integrate(pb.model, x, ub, p, st.dt, xn);
      x = xn;
      for (int j = 0; j < 2; ++j) {
        const double du = (u(j) - w.um(j, k - 1)) / st.sigma_u(j);
        c += du * du;
      }
    }
    if (k < kN && st.sigma_hitch > 0.0) {
      const double rh = (x(2) - x(5) - s0(7) - z[2 * k + 1]) / st.sigma_hitch;
      c += rh * rh;
    }
    const std::array<double, 6> h = {x(0), x(1), x(3), x(4), s0(7), s0(6)};
    for (int m = 0; m < 6; ++m) {
      if (w.mask[static_cast<std::size_t>(k)][static_cast<std::size_t>(m)]) {
        const double r = (h[static_cast<std::size_t>(m)] - w.y(m, k)) / st.sigma_y(m);
        c += r * r;
      }
    }
  }
  return c;
}

Bool eval_f(Index n, Number* x, Bool, Number* obj, UserDataPtr ud) {
  (void)n;
  *obj = objective(*static_cast<Problem*>(ud), x);
  return 1;
}
Bool eval_grad_f(Index n, Number* x, Bool, Number* grad, UserDataPtr ud) {
  const Problem& pb = *static_cast<Problem*>(ud);
  std::vector<double> z(x, x + n);
  for (Index i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double h = 1e-6 * std::max(1.0, std::abs(z[ui]));
    const double z0 = z[ui];
    z[ui] = z0 + h;
    const double fp = objective(pb, z.data());
    z[ui] = z0 - h;
    const double fm = objective(pb, z.data());
    z[ui] = z0;
    grad[i] = (fp - fm) / (2.0 * h);
  }
  return 1;
}
Bool eval_g(Index, Number*, Bool, Index, Number*, UserDataPtr) { return 1; }
Bool eval_jac_g(Index, Number*, Bool, Index, Index, Index*, Index*, Number*, UserDataPtr) { return 1; }
// Exact Hessian by central second differences of the objective (dense lower triangle).
Bool eval_h(Index n, Number* x, Bool, Number obj_factor, Index, Number*, Bool, Index, Index* iRow,
            Index* jCol, Number* values, UserDataPtr ud) {
  if (values == nullptr) {
    Index idx = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j) {
        iRow[idx] = i;
        jCol[idx] = j;
        ++idx;
      }
    }
    return 1;
  }
  const Problem& pb = *static_cast<Problem*>(ud);
  std::vector<double> z(x, x + n);
  std::vector<double> h(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    h[static_cast<std::size_t>(i)] = 1e-4 * std::max(1.0, std::abs(z[static_cast<std::size_t>(i)]));
  }
  const double f0 = objective(pb, z.data());
  Index idx = 0;
  for (Index i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    for (Index j = 0; j <= i; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      double v = 0.0;
      if (i == j) {
        const double zi = z[ui];
        z[ui] = zi + 2.0 * h[ui];
        const double fp = objective(pb, z.data());
        z[ui] = zi - 2.0 * h[ui];
        const double fm = objective(pb, z.data());
        z[ui] = zi;
        v = (fp - 2.0 * f0 + fm) / (4.0 * h[ui] * h[ui]);
      } else {
        const double zi = z[ui], zj = z[uj];
        double acc = 0.0;
        for (int si = -1; si <= 1; si += 2) {
          for (int sj = -1; sj <= 1; sj += 2) {
            z[ui] = zi + si * h[ui];
            z[uj] = zj + sj * h[uj];
            acc += si * sj * objective(pb, z.data());
          }
        }
        z[ui] = zi;
        z[uj] = zj;
        v = acc / (4.0 * h[ui] * h[uj]);
      }
      values[idx] = obj_factor * v;
      ++idx;
    }
  }
  return 1;
}

TEST(MheIpoptOracle, GaussNewtonAgreesWithIpoptOnRandomWindows) {
  std::mt19937 rng(2026U);
  std::uniform_int_distribution<int> pick_k(40, 820);
  double worst = 0.0;
  int windows_with_active_bound = 0;
  for (int trial = 0; trial < 6; ++trial) {
    Scenario sc;
    sc.seed = 100U + static_cast<std::uint32_t>(trial);
    sc.samples = pick_k(rng);
    if (trial % 2 == 1) {  // a slip step, so that some windows press on a bound
      sc.step_time = 0.2 * sc.samples - 8.0;
      sc.step_which = tt::solver::mhe::kSMu;
      sc.step_to = 0.7;
    }
    if (trial % 3 == 0) {
      sc.burst_at = sc.samples - 4;  // missing fixes inside the window
      sc.burst_len = 2;
    }
    sv::MheSettings<double> settings;
    if (trial % 2 == 0) {  // the steering-bias extension on, with a sensor offset to find
      sc.steer_offset = 0.0175;
      settings.estimate_steer_bias = true;
    }
    const auto d = generate(sc);
    auto m = std::make_unique<MheD>();
    const Trace tr = run_mhe<double, kN>(d, settings, m.get());
    ASSERT_TRUE(m->running());
    // Perturb the iterate so the oracle and Gauss-Newton both have work to do.
    Problem pb;
    pb.win = m->window();
    pb.st = m->settings();
    pb.model = m->model();
    std::vector<double> z0(kNz);
    for (int j = 0; j < kN; ++j) {
      z0[static_cast<std::size_t>(2 * j)] = m->iterate().u(0, j);
      z0[static_cast<std::size_t>(2 * j + 1)] = m->iterate().u(1, j);
    }
    for (int i = 0; i < tt::solver::mhe::kNs; ++i) {
      z0[static_cast<std::size_t>(2 * kN + i)] = m->iterate().s0(i);
    }
    ASSERT_EQ(m->refine(100, 1e-13), Status::kOk) << "trial " << trial;
    std::vector<double> zgn(kNz);
    for (int j = 0; j < kN; ++j) {
      zgn[static_cast<std::size_t>(2 * j)] = m->iterate().u(0, j);
      zgn[static_cast<std::size_t>(2 * j + 1)] = m->iterate().u(1, j);
    }
    for (int i = 0; i < tt::solver::mhe::kNs; ++i) {
      zgn[static_cast<std::size_t>(2 * kN + i)] = m->iterate().s0(i);
    }
    // Ipopt on the same problem.
    std::vector<double> xl(kNz, -1e19), xu(kNz, 1e19);
    for (int b = tt::solver::mhe::kSSlip0; b < tt::solver::mhe::kNs; ++b) {
      xl[static_cast<std::size_t>(2 * kN + b)] = pb.st.slip_min;
      xu[static_cast<std::size_t>(2 * kN + b)] = pb.st.slip_max;
    }
    IpoptProblem ip = CreateIpoptProblem(kNz, xl.data(), xu.data(), 0, nullptr, nullptr, 0,
                                         kNz * (kNz + 1) / 2, 0,
                                         &eval_f, &eval_g, &eval_grad_f, &eval_jac_g, &eval_h);
    ASSERT_NE(ip, nullptr);
    AddIpoptNumOption(ip, const_cast<char*>("tol"), 1e-8);  // above the FD-gradient noise
    AddIpoptIntOption(ip, const_cast<char*>("max_iter"), 200);
    AddIpoptNumOption(ip, const_cast<char*>("bound_relax_factor"), 0.0);  // bounds exactly
    AddIpoptStrOption(ip, const_cast<char*>("nlp_scaling_method"), const_cast<char*>("none"));
    AddIpoptIntOption(ip, const_cast<char*>("print_level"), 0);
    AddIpoptNumOption(ip, const_cast<char*>("bound_push"), 1e-12);
    AddIpoptNumOption(ip, const_cast<char*>("bound_frac"), 1e-12);
    AddIpoptStrOption(ip, const_cast<char*>("mu_strategy"), const_cast<char*>("adaptive"));
    std::vector<double> x = z0;
    for (int b = tt::solver::mhe::kSSlip0; b < tt::solver::mhe::kNs; ++b) {  // strictly inside for the interior point method
      auto& v = x[static_cast<std::size_t>(2 * kN + b)];
      v = std::min(std::max(v, pb.st.slip_min + 1e-9), pb.st.slip_max - 1e-9);
    }
    double obj = 0.0;
    const ApplicationReturnStatus rs =
        IpoptSolve(ip, x.data(), nullptr, &obj, nullptr, nullptr, nullptr, &pb);
    FreeIpoptProblem(ip);
    // Ipopt's own verdict, or (when it stalls at the noise floor of the finite-difference
    // gradient) first-order optimality of its final point checked here: projected gradient.
    std::vector<double> grad(kNz);
    (void)eval_grad_f(kNz, x.data(), 1, grad.data(), &pb);
    double pg = 0.0;
    for (int i = 0; i < kNz; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const double stepped = std::min(std::max(x[ui] - grad[ui], xl[ui]), xu[ui]);
      pg = std::max(pg, std::abs(x[ui] - stepped));
    }
    const bool ipopt_ok = rs == Solve_Succeeded || rs == Solved_To_Acceptable_Level ||
                          (rs == Maximum_Iterations_Exceeded && pg < 1e-5);
    EXPECT_TRUE(ipopt_ok) << "ipopt status " << rs << " projected gradient " << pg;
    double dmax = 0.0;
    for (int i = 0; i < kNz; ++i) {
      dmax = std::max(dmax, std::abs(x[static_cast<std::size_t>(i)] - zgn[static_cast<std::size_t>(i)]));
    }
    bool active = false;
    for (int b = tt::solver::mhe::kSSlip0; b < tt::solver::mhe::kNs; ++b) {
      active = active || zgn[static_cast<std::size_t>(2 * kN + b)] >= pb.st.slip_max - 1e-9;
    }
    windows_with_active_bound += active ? 1 : 0;
    std::printf("window %d (sample %d): max |z_gn - z_ipopt| = %.2e, cost gn %.9f ipopt %.9f, ipopt status %d, "
                "projected gradient %.1e%s\n", trial, sc.samples, dmax, objective(pb, zgn.data()), obj,
                static_cast<int>(rs), pg, active ? " (slip bound active)" : "");
    EXPECT_LE(dmax, 1e-5) << "trial " << trial;
    EXPECT_NEAR(objective(pb, zgn.data()), m->cost(), 1e-9 * (1.0 + obj));  // same objective
    worst = std::max(worst, dmax);
  }
  std::printf("worst component difference over all windows: %.2e\n", worst);
  EXPECT_GT(windows_with_active_bound, 0);
}

}  // namespace
