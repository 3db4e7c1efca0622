// L-BFGS memory: the secant equation and the Newton step on a quadratic, the dense BFGS update
// of the same pairs, the first step's
// scale, pairs kept and dropped, parameters at a bound, descent for any kept memory.
#include "opt/lbfgs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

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
  EXPECT_LT((d + s_last).norm(), 1e-6 * s_last.norm()) << d.transpose();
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

// the two-loop recursion against the dense BFGS inverse update of the same pairs (Nocedal and
// Wright, Eq. 6.17: H+ = (I - rho s y^T) H (I - rho y s^T) + rho s s^T, from H0 = gamma I with
// gamma = s.y / y.y of the newest pair), on pairs that are not conjugate: with conjugate pairs
// the first loop already leaves nothing for the second, so the Newton-step test above cannot see
// the second loop
TEST(LbfgsMemory, MatchesTheDenseBfgsUpdateOfItsPairs) {
  const int n = 6;
  const Eigen::MatrixXd A = spd(n);
  LbfgsMemory mem;
  std::vector<Eigen::VectorXd> ss, ys;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd s(n);
    for (int i = 0; i < n; ++i) s[i] = std::sin(1.0 + 3 * k + 0.7 * i);  // fixed, not conjugate
    ss.push_back(s);
    ys.push_back(A * s + 0.1 * Eigen::VectorXd::Constant(n, std::cos(k)));  // not exactly a quadratic's
    ASSERT_TRUE(mem.add(ss.back(), ys.back()));
  }
  const double gamma = ss.back().dot(ys.back()) / ys.back().squaredNorm();
  Eigen::MatrixXd H = gamma * Eigen::MatrixXd::Identity(n, n);
  for (size_t k = 0; k < ss.size(); ++k) {
    const double rho = 1.0 / ys[k].dot(ss[k]);
    const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n) - rho * ys[k] * ss[k].transpose();
    H = V.transpose() * H * V + rho * ss[k] * ss[k].transpose();
  }
  Eigen::VectorXd g(n);
  g << 0.3, -0.1, 0.7, 0.2, -0.4, 0.5;
  const Eigen::VectorXd want = -H * g;
  EXPECT_LT((mem.direction(g) - want).norm(), 1e-12 * want.norm()) << mem.direction(g).transpose();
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
