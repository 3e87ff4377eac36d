// Host-only study behind the tables in docs/mhe.md: horizon length, the articulation term, the
// sigma_v variant and the EKF baseline, pooled over 4 seeded laps of the figure-8 (10 s after
// initialisation excluded). Not a test: it prints a Markdown table.
//   cmake --build --preset host-release -j2 --target mhe_study && build/host-release/host_tests/solver/mhe/mhe_study
#include <cstdio>

#include "run_helpers.hpp"

namespace {

using namespace tt::test::mhe_truth;

struct Pool {
  double sq = 0.0;
  int n = 0;
  void add(const Trace& t, const std::vector<Sample>& d, int i, int from) {
    for (std::size_t k = static_cast<std::size_t>(from); k < d.size(); ++k) {
      const double e = t.est[k](i) - d[k].truth(i);
      sq += e * e;
      ++n;
    }
  }
  [[nodiscard]] double r() const { return n > 0 ? std::sqrt(sq / n) : 0.0; }
};

void row(const char* tag, const char* n, const Pool* p) {
  std::printf("| %s | %s | %.3f | %.3f | %.4f | %.3f | %.3f | %.3f |\n", tag, n, p[0].r() * 180.0 / kPi,
              p[1].r() * 180.0 / kPi, p[2].r(), p[3].r(), p[4].r(), p[5].r());
}

template <int N>
void run(const char* tag, const sv::MheSettings<double>& st, bool ekf) {
  constexpr int kIdx[6] = {2, 5, 0, 8, 9, 10};
  Pool m[6], e[6];
  for (std::uint32_t seed = 1U; seed <= 4U; ++seed) {
    Scenario sc;
    sc.seed = seed;
    const auto d = generate(sc);
    const Trace tm = run_mhe<double, N>(d, st);
    const int from = tm.first_valid + 50;
    for (int j = 0; j < 6; ++j) {
      m[j].add(tm, d, kIdx[j], from);
    }
    if (ekf) {
      const Trace te = run_ekf<double>(d, st);
      for (int j = 0; j < 6; ++j) {
        e[j].add(te, d, kIdx[j], from);
      }
    }
  }
  char nbuf[8];
  std::snprintf(nbuf, sizeof nbuf, "%d", N);
  row(tag, nbuf, m);
  if (ekf) {
    row("EKF, same settings", "-", e);
  }
}

}  // namespace

int main() {
  std::printf("| variant | N | theta RMS [deg] | psi RMS [deg] | x_t RMS [m] | mu RMS | kappa RMS | eta RMS |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  const sv::MheSettings<double> st;
  run<15>("default", st, true);
  run<5>("default", st, false);
  run<10>("default", st, false);
  run<20>("default", st, false);
  run<25>("default", st, false);
  sv::MheSettings<double> paper = st;
  paper.sigma_hitch = 0.0;
  run<15>("paper cost (no articulation term)", paper, true);
  sv::MheSettings<double> sv01 = st;
  sv01.sigma_y(tt::solver::mhe::kYV) = tt::solver::mhe::kSigmaVMatrix;
  run<15>("sigma_v = 0.01 (matrix variant)", sv01, false);
  return 0;
}
