// The estimators' measurement / input sanitising and model helpers (mhe_types.hpp): a fix is a
// pair, a bad input keeps the last valid one, the state Jacobian does not depend on the input
// Jacobian being asked for, angle wrapping for any input, the steering-rate weight.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/mhe_types.hpp"

namespace {

namespace sv = tt::solver;
namespace mh = tt::solver::mhe;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(MheSanitize, AFixWithOneBadCoordinateIsDroppedAsAPair) {
  sv::MheFaultCounters f;
  sv::Measurement<double> y;
  y << 1.0, kNaN, 3.0, 4.0, 0.1, 1.0;
  const sv::MeasurementValid m = mh::sanitize(y, sv::kAllValid, 1.0e5, f);
  EXPECT_FALSE(m[mh::kYXt]);
  EXPECT_FALSE(m[mh::kYYt]);
  EXPECT_TRUE(m[mh::kYXi]);
  EXPECT_EQ(f.nonfinite_rejected, 1U);
  EXPECT_EQ(f.tractor_gps_missing, 1U);
  EXPECT_EQ(f.trailer_gps_missing, 0U);
}

TEST(MheSanitize, InputWithOneNonFiniteComponentKeepsTheLastValidPair) {
  sv::MheFaultCounters f;
  sv::Input<double> last(0.1, -0.2);
  mh::sanitize_input(sv::Input<double>(0.3, kNaN), last, f);
  EXPECT_EQ(last(0), 0.1);
  EXPECT_EQ(last(1), -0.2);
  mh::sanitize_input(sv::Input<double>(kInf, 0.0), last, f);
  EXPECT_EQ(last(0), 0.1);
  EXPECT_EQ(f.input_rejected, 2U);
}

TEST(MheTransition, StateJacobianWithoutInputJacobianGivesTheSameStep) {
  sv::Model<double> model;
  sv::MheVec<double> s = sv::MheVec<double>::Zero();
  s(mh::kSV) = 1.0;
  s(mh::kSMu) = s(mh::kSKappa) = s(mh::kSEta) = 1.0;
  const sv::Input<double> u(0.1, -0.05);
  sv::MheVec<double> a, b;
  sv::MheMat<double> Xa, Xb;
  Eigen::Matrix<double, mh::kNs, sv::kNu> Bu;
  mh::transition(model, s, u, 0.2, a, &Xa, &Bu);
  mh::transition<double>(model, s, u, 0.2, b, &Xb, nullptr);
  EXPECT_EQ(a, b);
  EXPECT_EQ(Xa, Xb);
}

TEST(MheWrap, AnglesFarOutOfRangeAreWrappedIntoHalfOpenInterval) {
  const double pi = 3.141592653589793;
  const double in[] = {100.0, -100.0, 1.0e6, 4.0, -4.0, pi, -pi};
  for (double a : in) {
    const double w = mh::wrap_pi(a);
    EXPECT_GT(w, -pi - 1e-12) << a;
    EXPECT_LE(w, pi + 1e-12) << a;
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-6) << a;
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-6) << a;
  }
  EXPECT_DOUBLE_EQ(mh::wrap_pi(-pi), pi);  // -pi maps to +pi (half-open at the bottom)
}

TEST(MheWeights, SteeringRateTermWeightIsTheInverseVariance) {
  sv::MheSettings<double> s;
  s.sigma_du << 0.1, 0.0;
  sv::MheWeights<double> w;
  w.compute(s);
  EXPECT_NEAR(w.wd2(0), 100.0, 1e-9);
  EXPECT_EQ(w.wd2(1), 0.0);  // <= 0 disables the term
}

}  // namespace
