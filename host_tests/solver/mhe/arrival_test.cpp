// Householder triangularisation behind the square-root arrival-cost update.
#include <gtest/gtest.h>

#include <cstdlib>

#include "solver/householder.hpp"

namespace {

TEST(Householder, PreservesGramMatrixAndTriangularises) {
  std::srand(3U);
  using M = Eigen::Matrix<double, 41, 25>;
  for (int trial = 0; trial < 20; ++trial) {
    M a = M::Random();
    // zero rows (missing measurements) and zero columns must be harmless
    a.row(12).setZero();
    if (trial % 2 == 0) {
      a.col(3).setZero();
    }
    const Eigen::Matrix<double, 25, 25> gram = a.transpose() * a;
    M r = a;
    tt::solver::householder_triangularize(r, 24);
    const Eigen::Matrix<double, 25, 25> gram_r = r.transpose() * r;
    EXPECT_LT((gram - gram_r).cwiseAbs().maxCoeff(), 1e-11);
    for (int j = 0; j < 24; ++j) {
      EXPECT_GE(r(j, j), 0.0);
      for (int i = j + 1; i < 41; ++i) {
        EXPECT_EQ(r(i, j), 0.0);
      }
    }
  }
}

TEST(Householder, FloatAgreesWithDouble) {
  std::srand(5U);
  using Md = Eigen::Matrix<double, 30, 12>;
  const Md a = Md::Random();
  Md rd = a;
  tt::solver::householder_triangularize(rd, 11);
  Eigen::Matrix<float, 30, 12> rf = a.cast<float>();
  tt::solver::householder_triangularize(rf, 11);
  EXPECT_LT((rd.cast<float>() - rf).cwiseAbs().maxCoeff(), 1e-4F);
}

}  // namespace
