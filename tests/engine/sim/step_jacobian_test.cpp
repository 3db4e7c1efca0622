// StepJacobian (diff/step_jacobian.hpp): the Woodbury solve with a step's Hessian factor and
// the Coulomb law's load columns, against a dense solve of the same matrix H + L.
#include "sim/step_jacobian.hpp"

#include <random>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "../test_robots.hpp"
#include "diff/finite_difference.hpp"
#include "sim/step_problem.hpp"

namespace sinew {
namespace {

TEST(StepJacobian, SolvesTheHessianPlusTheLoadColumnsAndItsTranspose) {
  auto robot = testing::make_box_robot();
  robot.spec.ground.friction_model = FrictionModel::kCoulomb;
  robot.spec.ground.coulomb_friction = 0.8;
  robot.spec.ground.coulomb_slip_speed = 1e-2;  // some nodes in the stick zone, some sliding
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  const int n = model->num_dofs();
  // a sunk, deformed state that slides relative to its previous one
  const Eigen::VectorXd x = deformed_test_state(*model, 3, 2e-3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> slip(-5e-4, 5e-4);
  Eigen::VectorXd x_prev = x;
  for (int d = 0; d < n; ++d) x_prev[d] += slip(rng);
  StepProblem p;
  p.model = model.get();
  p.x_prev = &x_prev;
  p.x_prev2 = &x_prev;
  p.motor_controls = Eigen::VectorXd::Zero(model->num_motors());
  ASSERT_TRUE(p.implicit_load());
  p.friction_load = &x;
  BlockMatrix H(model->pattern.get());
  p.evaluate(x, nullptr, &H);
  SparseCholesky chol(*model->pattern);
  ASSERT_TRUE(chol.factorize(H, model->pinned));
  const StepCouplings c = step_couplings(p, x);
  ASSERT_FALSE(c.d_grad_d_load.empty());
  const StepJacobian J(*model, chol, c.d_grad_d_load);
  EXPECT_GT(J.rank(), 4) << "nodes in contact carry load columns";

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int d = 0; d < n; ++d) A.col(d) = H.multiply(Eigen::VectorXd::Unit(n, d));
  for (int i = 0; i < model->num_nodes(); ++i) A.block<3, 3>(3 * i, 3 * i) += c.d_grad_d_load[i];
  EXPECT_GT((A - A.transpose()).norm(), 1e-6 * A.norm()) << "the load makes the Jacobian unsymmetric";
  const Eigen::MatrixXd R = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd X = J.solve(R);
  EXPECT_LT((A * X - R).norm(), 1e-9 * R.norm());
  const Eigen::VectorXd r = R.col(0);
  const Eigen::VectorXd y = J.solve_transpose(r);
  EXPECT_LT((A.transpose() * y - r).norm(), 1e-9 * r.norm());
  // without load columns it is the Hessian's solve
  const StepJacobian plain(*model, chol, {});
  EXPECT_EQ(plain.rank(), 0);
  EXPECT_LT((H.multiply(plain.solve(R).col(1)) - R.col(1)).norm(), 1e-9 * R.norm());
}

}  // namespace
}  // namespace sinew
