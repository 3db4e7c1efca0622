#pragma once
#include <atomic>
// The time stepper: Newton's method with a backtracking line search on the
// step problem (sim/step_problem.hpp), sparse Cholesky through CHOLMOD.
// A Simulator is the mutable workspace for one immutable Model: it owns the
// symbolic factorization, the Hessian storage and the numeric factor. It is
// not thread-safe; make one per thread (they can share the Model).
#include <memory>
#include <string>

#include <Eigen/Core>

#include "model/block_pattern.hpp"
#include "model/model.hpp"
#include "sim/cholesky.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

enum class StepStatus {
  kConverged,           // residual below tolerance
  kIterationLimit,      // Newton ran out of iterations; x is the best iterate
  kLineSearchFailed,    // no decrease along the Newton direction (x is the last accepted iterate)
  kNonFinite,           // NaN or infinity in the energy, gradient or controls
  kNotPositiveDefinite, // even the regularized Hessian could not be factorized
  kCancelled,           // NewtonOptions::cancel was set: x is the last accepted iterate
};
const char* to_string(StepStatus status);
inline bool succeeded(StepStatus s) { return s == StepStatus::kConverged; }

struct StepReport {
  StepStatus status = StepStatus::kConverged;
  int iterations = 0;        // Newton iterations
  int factorizations = 0;    // numeric factorizations (iterations that reused an earlier one need none)
  int line_search_halvings = 0;
  bool projected = false;    // the exact Hessian was indefinite somewhere and a PSD projection was used
  double residual = 0;       // max node residual force / robot weight at the returned x
  double energy = 0;         // Phi at the returned x
  double seconds = 0;        // wall time of the step
  double factorization_seconds = 0;
  bool converged_factorization = false;  // NewtonOptions::factorize_at_convergence factorized the returned x
  int load_passes = 0;       // Newton solves with the friction's load moved to the last solution (Coulomb law)
  bool operator==(const StepReport&) const = default;
};

struct NewtonOptions {
  int max_iterations = 30;      // numeric factorizations per step while Newton struggles (up to 4x while each lowers
                                // the energy; cheap reuse iterations: 4x the factorizations)
  // checked before every Newton iteration: a hard step can take hundreds of iterations,
  // and a user's cancel should not wait for them
  const std::atomic<bool>* cancel = nullptr;
  double tolerance = 1e-6;      // max_i |grad_i| / (total mass * |g|), pinned DOFs excluded
  double armijo = 1e-4;
  int max_halvings = 40;
  // the Coulomb law's normal load is the step's own solution: Newton solves with the load
  // fixed, each from the last (StepProblem::implicit_load), at most this many
  int max_load_passes = 40;
  // try the last factorization (previous iteration or time step) before factorizing anew
  bool reuse_factorization = true;
  // on convergence, also factorize the exact Hessian at the converged state: the matrix a
  // sensitivity pass needs at that step, and the next step's first preconditioner. Off: it
  // costs one more factorization per step in the (sequential) rollout, and measured
  // (sinew_bench --only reuse) it saves fewer than that in the next steps.
  bool factorize_at_convergence = false;
};

class Simulator {
 public:
  explicit Simulator(std::shared_ptr<const Model> model);

  const Model& model() const { return *model_; }
  std::shared_ptr<const Model> model_ptr() const { return model_; }
  NewtonOptions& options() { return options_; }

  // one implicit Euler step: x (out) from x_prev = x^{k-1}, x_prev2 = x^{k-2} and the
  // motors' controls at step k. The initial guess is the inertial prediction;
  // pinned DOFs keep their x_prev values. With the Coulomb law the friction's normal load
  // is x itself: Newton with the load fixed, the load moved to the solution, again, until a
  // solve needs no iteration (its residual with the load at x is below the tolerance).
  StepReport step(const Eigen::VectorXd& x_prev, const Eigen::VectorXd& x_prev2, const Eigen::VectorXd& controls,
                  Eigen::VectorXd& x, ControlMode mode = ControlMode::kContraction);

  // quasi-static equilibrium: x is the initial guess (and the pinned values) on entry,
  // the equilibrium on exit. friction_anchor, if given, anchors ground friction.
  StepReport solve_static(const Eigen::VectorXd& controls, Eigen::VectorXd& x,
                          const Eigen::VectorXd* friction_anchor = nullptr,
                          ControlMode mode = ControlMode::kContraction);

  // Newton on an arbitrary step problem; x: initial guess in, solution out
  StepReport minimize(const StepProblem& problem, Eigen::VectorXd& x);


  // forgets the kept factorization, so the next step starts from an exact Hessian: a rollout
  // after this depends only on its own inputs (not on what this simulator solved before)
  void reset_warm_start() { factor_valid_ = false; }

  // the residual measure used for convergence
  double residual(const Eigen::VectorXd& grad) const;

 private:
  std::shared_ptr<const Model> model_;
  NewtonOptions options_;
  BlockMatrix hessian_;
  StepReport implicit_load_step(StepProblem problem, Eigen::VectorXd& x);
  StepReport implicit_load_solve(StepProblem problem, Eigen::VectorXd& x);
  std::unique_ptr<SparseCholesky> cholesky_;
  double weight_scale_ = 1;
  double elastic_round_off_ = 0;  // [J] 1000 mu V eps: a thousand times the elastic energy's round-off
  bool factor_valid_ = false;  // cholesky_ holds a successful factorization (of some nearby Hessian)
};

}  // namespace sinew
