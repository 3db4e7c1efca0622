// L-BFGS memory: the secant equation and the Newton step on a quadratic, the first step's
// scale, pairs kept and dropped, parameters at a bound, descent for any kept memory.
#include "opt/lbfgs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include <Eigen/Dense>

namespace sinew {
namespace {

Eigen::MatrixXd spd(int n) {
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = 1.0 / (1 + i + j);  // Hilbert-like, symmetric
  return a + n * Eigen::MatrixXd::Identity(n, n);
}

// on a quadratic (y = A s) the inverse-Hessian model satisfies the newest pair's secant
// equation H y = s, so the direction for pg = y is exactly -s
TEST(LbfgsMemory, SatisfiesTheNewestSecantEquation) {
  const int n = 6;
  const Eigen::MatrixXd A = spd(n);
  LbfgsMemory mem;
  Eigen::VectorXd s_last;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
    s[k] = 1e-3;
    s[(k + 2) % n] = -5e-4;
    ASSERT_TRUE(mem.add(s, A * s));
    s_last = s;
  }
  const Eigen::VectorXd d = mem.direction(A * s_last);
  EXPECT_LT((d + s_last).norm(), 1e-12 * s_last.norm() * 1e6) << d.transpose();
}

// with n independent pairs of a quadratic in n dimensions, BFGS's inverse is A^-1 exactly
// (the updates are exact on the span of the pairs): the direction is Newton's
TEST(LbfgsMemory, WithAFullMemoryOnAQuadraticGivesTheNewtonStep) {
  const int n = 5;
  const Eigen::MatrixXd A = spd(n);
  LbfgsMemory mem(n);
  // conjugate directions give the exact inverse after n updates
  const Eigen::MatrixXd L = A.llt().matrixL();
  const Eigen::MatrixXd S = L.transpose().triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n, n));
  for (int k = 0; k < n; ++k) ASSERT_TRUE(mem.add(S.col(k), A * S.col(k)));
  Eigen::VectorXd g(n);
  g << 0.3, -0.1, 0.7, 0.2, -0.4;
  const Eigen::VectorXd newton = -A.ldlt().solve(g);
  EXPECT_LT((mem.direction(g) - newton).norm(), 1e-10 * newton.norm()) << mem.direction(g).transpose();
}

TEST(LbfgsMemory, FirstStepMovesNoParameterMoreThanOneMillimetre) {
  LbfgsMemory mem;
  Eigen::VectorXd g(3);
  g << 40.0, -200.0, 5.0;
  const Eigen::VectorXd d = mem.direction(g);
  EXPECT_NEAR(d.cwiseAbs().maxCoeff(), 1e-3, 1e-15);
  EXPECT_NEAR(d[1], 1e-3, 1e-15);  // against the gradient
  EXPECT_LT(d.dot(g), 0);
}

TEST(LbfgsMemory, KeepsOnlyPairsWithPositiveCurvatureAndAtMostItsCapacity) {
  LbfgsMemory mem(3);
  const Eigen::VectorXd s = Eigen::VectorXd::Unit(2, 0);
  EXPECT_FALSE(mem.add(s, -s));                      // negative curvature
  EXPECT_FALSE(mem.add(s, Eigen::VectorXd::Unit(2, 1)));  // s.y = 0
  EXPECT_TRUE(mem.empty());
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(mem.add(s, (1 + k) * s));
  EXPECT_EQ(mem.size(), 3u);
  mem.clear();
  EXPECT_TRUE(mem.empty());
}

// a parameter held at a bound (projected gradient 0) does not move, whatever the memory says
TEST(LbfgsMemory, ParametersAtABoundDoNotMove) {
  const int n = 4;
  const Eigen::MatrixXd A = spd(n);
  LbfgsMemory mem;
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd s = Eigen::VectorXd::Constant(n, 1e-3) + 1e-3 * Eigen::VectorXd::Unit(n, k);
    ASSERT_TRUE(mem.add(s, A * s));
  }
  Eigen::VectorXd pg(n);
  pg << 0.5, 0.0, -0.2, 0.1;
  const Eigen::VectorXd d = mem.direction(pg);
  EXPECT_EQ(d[1], 0.0);
  EXPECT_LT(d.dot(pg), 0);
}

// every pair kept has s.y > 0, so the model is positive definite and the direction descends for
// any memory and any set of parameters at a bound (pg_f . H_ff pg_f > 0): drawn at random here
TEST(LbfgsMemory, DescendsForAnyKeptMemoryAndAnyBoundsHeld) {
  std::srand(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;
    LbfgsMemory mem(4);
    for (int k = 0; k < 6; ++k) mem.add(Eigen::VectorXd::Random(n), Eigen::VectorXd::Random(n));
    Eigen::VectorXd pg = Eigen::VectorXd::Random(n);
    for (int p = 0; p < n; ++p)
      if ((trial + p) % 3 == 0) pg[p] = 0;
    if (pg.norm() == 0) continue;
    const Eigen::VectorXd d = mem.direction(pg);
    EXPECT_LT(d.dot(pg), 0) << "trial " << trial << ", " << mem.size() << " pairs";
    for (int p = 0; p < n; ++p) {
      if (pg[p] == 0) {
        EXPECT_EQ(d[p], 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace sinew
