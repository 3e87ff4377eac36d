// Oracle test: the discretised OCP of the NMPC (same RK4 discretisation, same cost and bounds)
// solved by Ipopt to tight tolerance, against the Gauss-Newton iteration run to convergence.
// Ipopt sees the dynamics through a textbook dense RK4 with its variational equations (not the
// structured integrator the NMPC uses) and an exact-Jacobian, finite-difference Hessian.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "solver/nmpc.hpp"

namespace tt::solver {
namespace {

using S = double;
constexpr int kNz = kNx + kNu + kNp;
using Gmat = Eigen::Matrix<S, kNx, kNz>;

void textbook_rk4(const Model<S>& m, const State<S>& x0, const Input<S>& u, const Params<S>& p,
                  State<S>& x, Gmat& G) {
  x = x0;
  G.setZero();
  G.leftCols<kNx>().setIdentity();
  const S h = kTs / kRk4Steps;
  auto deriv = [&](const State<S>& xs, const Gmat& Gs, State<S>& dx, Gmat& dG) {
    StateJac<S> Ac;
    InputJac<S> Bc;
    ParamJac<S> Pc;
    m.jacobians(xs, u, p, dx, Ac, Bc, Pc);
    dG = Ac * Gs;
    dG.middleCols<kNu>(kNx) += Bc;
    dG.rightCols<kNp>() += Pc;
  };
  for (int i = 0; i < kRk4Steps; ++i) {
    State<S> k1, k2, k3, k4;
    Gmat K1, K2, K3, K4;
    deriv(x, G, k1, K1);
    deriv(x + 0.5 * h * k1, G + 0.5 * h * K1, k2, K2);
    deriv(x + 0.5 * h * k2, G + 0.5 * h * K2, k3, K3);
    deriv(x + h * k3, G + h * K3, k4, K4);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    G += h / 6.0 * (K1 + 2.0 * K2 + 2.0 * K3 + K4);
  }
}

struct Ocp {
  State<S> x0;
  Params<S> p;
  StateRefs<S> xref;
  Input<S> uref;
  NmpcSettings st;
};

// Cost of an input trajectory, simulated from x0 (the NMPC convention, nmpc.hpp).
S simulate_cost(const Model<S>& m, const Ocp& o, const std::vector<S>& u) {
  State<S> x = o.x0;
  S j = 0.0;
  for (int k = 0; k < kN; ++k) {
    const Input<S> uk(u[static_cast<std::size_t>(2 * k)], u[static_cast<std::size_t>(2 * k + 1)]);
    for (int i = 0; i < kNu; ++i) {
      j += o.st.r[static_cast<std::size_t>(i)] * (uk(i) - o.uref(i)) * (uk(i) - o.uref(i));
    }
    State<S> xn;
    Gmat G;
    textbook_rk4(m, x, uk, o.p, xn, G);
    x = xn;
    const auto& w = (k + 1 == kN) ? o.st.s : o.st.q;
    for (int i = 0; i < kNx; ++i) {
      const S e = x(i) - o.xref(i, k + 1);
      j += w[static_cast<std::size_t>(i)] * e * e;
    }
  }
  return j;
}

// z = [u_0 .. u_{N-1} (2N), s_1 .. s_N (6N)]; g_k = s_{k+1} - F(s_k, u_k) = 0.
class OcpNlp : public Ipopt::TNLP {
 public:
  OcpNlp(const Ocp& o, const Model<S>& m) : o_(o), m_(m) {}
  std::vector<S> z_opt;
  S f_opt = 0.0;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = kNu * kN + kNx * kN;
    m = kNx * kN;
    nnz_jac = kN * (kNx + kNx * kNu) + (kN - 1) * kNx * kNx;
    nnz_h = 3 + (kN - 1) * 36 + kNx;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = -1e19;
      xu[i] = 1e19;
    }
    for (int k = 0; k < kN; ++k) {
      for (int i = 0; i < kNu; ++i) {
        xl[kNu * k + i] = o_.st.u_min[static_cast<std::size_t>(i)];
        xu[kNu * k + i] = o_.st.u_max[static_cast<std::size_t>(i)];
      }
    }
    for (int i = 0; i < m; ++i) {
      gl[i] = 0.0;
      gu[i] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* z, bool, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool, Ipopt::Number*) override {
    // Simulated from x0 with u = uref clamped (the same cold start as the NMPC).
    State<S> x = o_.x0;
    for (int k = 0; k < kN; ++k) {
      Input<S> u = o_.uref;
      for (int i = 0; i < kNu; ++i) {
        u(i) = std::min(std::max(u(i), o_.st.u_min[static_cast<std::size_t>(i)]), o_.st.u_max[static_cast<std::size_t>(i)]);
        z[kNu * k + i] = u(i);
      }
      State<S> xn;
      Gmat G;
      textbook_rk4(m_, x, u, o_.p, xn, G);
      x = xn;
      for (int i = 0; i < kNx; ++i) {
        z[kNu * kN + kNx * k + i] = x(i);
      }
    }
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number& f) override {
    f = 0.0;
    for (int k = 0; k < kN; ++k) {
      for (int i = 0; i < kNu; ++i) {
        const S e = z[kNu * k + i] - o_.uref(i);
        f += o_.st.r[static_cast<std::size_t>(i)] * e * e;
      }
      const auto& w = (k + 1 == kN) ? o_.st.s : o_.st.q;
      for (int i = 0; i < kNx; ++i) {
        const S e = z[kNu * kN + kNx * k + i] - o_.xref(i, k + 1);
        f += w[static_cast<std::size_t>(i)] * e * e;
      }
    }
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number* g) override {
    for (int k = 0; k < kN; ++k) {
      for (int i = 0; i < kNu; ++i) {
        g[kNu * k + i] = 2.0 * o_.st.r[static_cast<std::size_t>(i)] * (z[kNu * k + i] - o_.uref(i));
      }
      const auto& w = (k + 1 == kN) ? o_.st.s : o_.st.q;
      for (int i = 0; i < kNx; ++i) {
        const int idx = kNu * kN + kNx * k + i;
        g[idx] = 2.0 * w[static_cast<std::size_t>(i)] * (z[idx] - o_.xref(i, k + 1));
      }
    }
    return true;
  }
  void node(const Ipopt::Number* z, int k, State<S>& s, Input<S>& u) const {
    s = k == 0 ? o_.x0 : State<S>(Eigen::Map<const State<S>>(z + kNu * kN + kNx * (k - 1)));
    u = Eigen::Map<const Input<S>>(z + kNu * k);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (int k = 0; k < kN; ++k) {
      State<S> s;
      Input<S> u;
      node(z, k, s, u);
      State<S> xn;
      Gmat G;
      textbook_rk4(m_, s, u, o_.p, xn, G);
      for (int i = 0; i < kNx; ++i) {
        g[kNx * k + i] = z[kNu * kN + kNx * k + i] - xn(i);
      }
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    int e = 0;
    for (int k = 0; k < kN; ++k) {
      Gmat G;
      if (values != nullptr) {
        State<S> s;
        Input<S> u;
        node(z, k, s, u);
        State<S> xn;
        textbook_rk4(m_, s, u, o_.p, xn, G);
      }
      for (int i = 0; i < kNx; ++i) {
        if (values == nullptr) {
          iRow[e] = kNx * k + i;
          jCol[e] = kNu * kN + kNx * k + i;
        } else {
          values[e] = 1.0;
        }
        ++e;
        for (int j = 0; j < kNu; ++j) {
          if (values == nullptr) {
            iRow[e] = kNx * k + i;
            jCol[e] = kNu * k + j;
          } else {
            values[e] = -G(i, kNx + j);
          }
          ++e;
        }
        if (k > 0) {
          for (int j = 0; j < kNx; ++j) {
            if (values == nullptr) {
              iRow[e] = kNx * k + i;
              jCol[e] = kNu * kN + kNx * (k - 1) + j;
            } else {
              values[e] = -G(i, j);
            }
            ++e;
          }
        }
      }
    }
    return true;
  }
  // Hessian of the Lagrangian: objective diagonal plus -lambda_k' d2F_k, the latter by central
  // differences of the exact RK4 Jacobians (affects only Ipopt's convergence rate, not its
  // converged point). Per stage k >= 1 the block over (s_k, u_k) (8 x 8, lower triangle), for
  // k = 0 over u_0, and the diagonal of s_N.
  static int gidx_s(int k, int i) { return kNu * kN + kNx * (k - 1) + i; }
  static int gidx_u(int k, int j) { return kNu * k + j; }
  bool eval_h(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override {
    int e = 0;
    for (int k = 0; k < kN; ++k) {
      const int nloc = k == 0 ? kNu : kNx + kNu;
      const int off = k == 0 ? kNx : 0;  // local index offset into w = (s, u)
      Eigen::Matrix<S, 8, 8> M = Eigen::Matrix<S, 8, 8>::Zero();
      if (values != nullptr) {
        State<S> s;
        Input<S> u;
        node(z, k, s, u);
        const Eigen::Map<const State<S>> lam(lambda + kNx * k);
        auto phi = [&](const State<S>& ss, const Input<S>& uu) {
          State<S> xn;
          Gmat G;
          textbook_rk4(m_, ss, uu, o_.p, xn, G);
          return Eigen::Matrix<S, 8, 1>(G.leftCols<kNx + kNu>().transpose() * lam);
        };
        const S h = 1e-5;
        for (int j = off; j < 8; ++j) {
          State<S> sa = s, sb = s;
          Input<S> ua = u, ub = u;
          if (j < kNx) {
            sa(j) += h;
            sb(j) -= h;
          } else {
            ua(j - kNx) += h;
            ub(j - kNx) -= h;
          }
          M.col(j) = -(phi(sa, ua) - phi(sb, ub)) / (2.0 * h);
        }
        M = 0.5 * (M + M.transpose()).eval();
        if (k >= 1) {
          for (int i = 0; i < kNx; ++i) {
            M(i, i) += sigma * 2.0 * o_.st.q[static_cast<std::size_t>(i)];
          }
        }
        for (int j = 0; j < kNu; ++j) {
          M(kNx + j, kNx + j) += sigma * 2.0 * o_.st.r[static_cast<std::size_t>(j)];
        }
      }
      for (int a = off; a < off + nloc; ++a) {
        for (int b = off; b <= a; ++b) {
          const int ga = a < kNx ? gidx_s(k, a) : gidx_u(k, a - kNx);
          const int gb = b < kNx ? gidx_s(k, b) : gidx_u(k, b - kNx);
          if (values == nullptr) {
            iRow[e] = std::max(ga, gb);
            jCol[e] = std::min(ga, gb);
          } else {
            values[e] = M(a, b);
          }
          ++e;
        }
      }
    }
    for (int i = 0; i < kNx; ++i) {
      if (values == nullptr) {
        iRow[e] = gidx_s(kN, i);
        jCol[e] = gidx_s(kN, i);
      } else {
        values[e] = sigma * 2.0 * o_.st.s[static_cast<std::size_t>(i)];
      }
      ++e;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* z,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number f,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    z_opt.assign(z, z + n);
    f_opt = f;
  }

 private:
  Ocp o_;
  Model<S> m_;
};

Ocp random_ocp(std::mt19937& rng, int trial) {
  std::uniform_real_distribution<S> uni(-1.0, 1.0);
  Ocp o;
  // Reference: a line or an arc of curvature +-0.1 at 1 m/s from the origin, heading h0.
  const S h0 = 3.0 * uni(rng);
  const S kappa = (trial % 3 == 0) ? 0.0 : ((trial % 3 == 1) ? 0.1 : -0.1);
  for (int k = 0; k <= kN; ++k) {
    const S s = kTs * k;
    S x = 0, y = 0, h = h0 + kappa * s;
    if (kappa == 0.0) {
      x = s * std::cos(h0);
      y = s * std::sin(h0);
    } else {
      x = (std::sin(h) - std::sin(h0)) / kappa;
      y = -(std::cos(h) - std::cos(h0)) / kappa;
    }
    o.xref.col(k) << x, y, h, x - 2.4 * std::cos(h0), y - 2.4 * std::sin(h0), h;
  }
  // Initial state: offsets up to 1 m laterally/longitudinally and 0.3 rad in heading (larger
  // offsets on every fifth trial, so that input bounds become active).
  const S big = (trial % 5 == 0) ? 3.0 : 1.0;
  o.x0 << big * uni(rng), big * uni(rng), h0 + 0.3 * uni(rng), -2.4 * std::cos(h0) + big * uni(rng),
      -2.4 * std::sin(h0) + big * uni(rng), h0 + 0.3 * uni(rng);
  o.p << 1.0 + 0.5 * uni(rng), 0.75 + 0.25 * uni(rng), 0.75 + 0.25 * uni(rng), 0.75 + 0.25 * uni(rng),
      0.1 * uni(rng);
  o.uref << 0.3 * uni(rng), 0.2 * uni(rng);
  return o;
}

TEST(NmpcIpoptOracle, ConvergedGaussNewtonMatchesIpopt) {
  std::mt19937 rng(31415U);
  const NmpcSettings st;
  const Model<S> model(st.geometry, st.variant);
  S worst_u = 0.0;
  S worst_cost = 0.0;
  int active_cases = 0;
  int max_gn = 0;
  constexpr int kCases = 50;
  for (int trial = 0; trial < kCases; ++trial) {
    Ocp o = random_ocp(rng, trial);
    o.st = st;
    // Gauss-Newton to convergence (cap raised).
    Nmpc<S> nmpc;
    ASSERT_EQ(nmpc.init(st), Status::kOk);
    Input<S> u0;
    int gn = 0;
    ASSERT_EQ(nmpc.solve(o.x0, o.p, o.xref, o.uref, u0, 100, 1e-11, gn), Status::kOk) << "trial " << trial;
    max_gn = std::max(max_gn, gn);
    std::vector<S> u_gn(2 * kN);
    for (int k = 0; k < kN; ++k) {
      u_gn[static_cast<std::size_t>(2 * k)] = nmpc.predicted_inputs()(0, k);
      u_gn[static_cast<std::size_t>(2 * k + 1)] = nmpc.predicted_inputs()(1, k);
    }
    active_cases += nmpc.stats().active_bounds > 0 ? 1 : 0;
    const S cost_gn = simulate_cost(model, o, u_gn);
    EXPECT_LT(std::abs(nmpc.trajectory_cost() - cost_gn), 1e-8 * std::max(1.0, cost_gn));
    // Ipopt.
    Ipopt::SmartPtr<OcpNlp> nlp = new OcpNlp(o, model);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", 1e-12);
    app->Options()->SetNumericValue("acceptable_tol", 1e-10);
    app->Options()->SetIntegerValue("max_iter", 3000);
    ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
    const Ipopt::ApplicationReturnStatus ist = app->OptimizeTNLP(nlp);
    ASSERT_TRUE(ist == Ipopt::Solve_Succeeded || ist == Ipopt::Solved_To_Acceptable_Level)
        << "trial " << trial << " ipopt status " << static_cast<int>(ist);
    const S du = std::max(std::abs(nlp->z_opt[0] - u0(0)), std::abs(nlp->z_opt[1] - u0(1)));
    const S dcost = std::abs(cost_gn - nlp->f_opt) / std::max(1e-12, std::abs(nlp->f_opt));
    worst_u = std::max(worst_u, du);
    worst_cost = std::max(worst_cost, dcost);
    EXPECT_LT(du, 1e-4) << "trial " << trial;
    EXPECT_LT(dcost, 1e-6) << "trial " << trial << " gn " << cost_gn << " ipopt " << nlp->f_opt;
  }
  std::printf("Ipopt oracle, %d cases (%d with active bounds): worst |u0 - u0_ipopt| %.3e rad, "
              "worst relative cost gap %.3e, max GN iterations %d\n",
              kCases, active_cases, worst_u, worst_cost, max_gn);
  EXPECT_GE(active_cases, 5);
}

}  // namespace
}  // namespace tt::solver
