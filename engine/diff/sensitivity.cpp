#include "diff/sensitivity.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "sim/step_jacobian.hpp"
#include "energy/cable.hpp"
#include "sim/cholesky.hpp"
#include "sim/simulator.hpp"

namespace sinew {
namespace {

constexpr const char* kCancelledMessage = "sensitivity pass cancelled";

using Clock = std::chrono::steady_clock;

}  // namespace

Status solve_sensitivity_recurrence(const Model& m, const Trajectory& tr, const RecurrenceInputs& in,
                                    const SensitivityOptions& options, RecurrenceStats* stats) {
  const int K = tr.steps();
  if (!tr.ok()) return Error::solver("sensitivities need a complete trajectory; step " +
                                     std::to_string(tr.failed_step) + " did not converge");
  const int n = m.num_dofs(), P = in.columns;

  // workers: each owns its Hessian and CHOLMOD factor; worker w factorizes steps
  // w, w + T, ... and solves them once the previous two steps are done
  const int T = std::max(1, std::min(options.threads, 8));
  struct Worker {
    explicit Worker(const Model& m) : hessian(m.pattern.get()), cholesky(*m.pattern) {}
    BlockMatrix hessian;
    SparseCholesky cholesky;
  };
  std::vector<std::unique_ptr<Worker>> workers;
  for (int w = 0; w < T; ++w) workers.push_back(std::make_unique<Worker>(m));
  std::vector<int> worker_factorizations(T, 0);

  // X[k + 1] = dx_k/dz for k = -1..K
  std::vector<Eigen::MatrixXd> X(K + 2);
  X[0] = in.X_prev.size() ? in.X_prev : Eigen::MatrixXd::Zero(n, P);
  X[1] = in.X0.size() ? in.X0 : Eigen::MatrixXd::Zero(n, P);
  std::mutex mu;
  std::condition_variable cv;
  int done = 0;  // steps 1..done are solved
  std::string failure;
  std::vector<double> fact_seconds(T, 0.0);

  auto worker_steps = [&](int w) {
    Worker& wk = *workers[w];
    for (int k = 1 + w; k <= K; k += T) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure.empty()) return;
        if (options.cancel && options.cancel->load()) {
          failure = kCancelledMessage;
          cv.notify_all();
          return;
        }
      }
      const StepProblem p = step_problem(m, tr, k);
      const Eigen::VectorXd& xk = tr.states[k];
      // the exact Hessian and couplings do not depend on the recurrence: overlap them
      // (the rollout's last factorization was of a nearby iterate, not of x_k)
      const auto tf = Clock::now();
      wk.hessian.set_zero();
      p.evaluate(xk, nullptr, &wk.hessian);
      const bool ok = wk.cholesky.factorize(wk.hessian, m.pinned);
      fact_seconds[w] += std::chrono::duration<double>(Clock::now() - tf).count();
      ++worker_factorizations[w];
      if (!ok) {
        std::lock_guard<std::mutex> lock(mu);
        failure = "the exact Hessian of step " + std::to_string(k) +
                  " is not positive definite, so its sensitivities are not defined (the state is not a stable "
                  "equilibrium of the step); try a smaller time step or a tighter Newton tolerance";
        cv.notify_all();
        return;
      }
      const StepCouplings couplings = step_couplings(p, xk);
      // rhs = -(direct_k + C1_k X_{k-1} + C2_k X_{k-2})
      Eigen::MatrixXd rhs = -in.direct(k, p, xk, couplings);

      // wait for X_{k-1} (and so X_{k-2})
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return done >= k - 1 || !failure.empty(); });
        if (!failure.empty()) return;
      }
      const Eigen::MatrixXd& X1 = X[k];
      const Eigen::MatrixXd& X2 = X[k - 1];
      rhs.noalias() -= couplings.prev_product(X1);
      for (int i = 0; i < m.num_nodes(); ++i)
        rhs.middleRows<3>(3 * i).noalias() -= couplings.d_grad_d_prev2[i] * X2.middleRows<3>(3 * i);
      if (!m.pinned.empty())
        for (int d = 0; d < n; ++d)
          if (m.pinned[d]) rhs.row(d).setZero();
      // A_k X_k = rhs, A_k = H_k (+ the friction load's columns under the Coulomb law)
      Eigen::MatrixXd Xk = StepJacobian(m, wk.cholesky, couplings.d_grad_d_load).solve(rhs);
      if (in.on_state) in.on_state(k, Xk);
      if (options.on_state) options.on_state(k, Xk);  // in order: k follows k-1
      {
        std::lock_guard<std::mutex> lock(mu);
        X[k + 1] = std::move(Xk);
        if (k >= 2) X[k - 1].resize(0, 0);  // no longer needed
        done = k;
      }
      cv.notify_all();
    }
  };

  // no exception leaves a worker (a CHOLMOD allocation failure becomes this pass's error)
  auto worker = [&](int w) {
    try {
      worker_steps(w);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mu);
      if (failure.empty()) failure = std::string("sensitivity pass: ") + e.what();
      cv.notify_all();
    }
  };
  if (T == 1) {
    worker(0);
  } else {
    std::vector<std::thread> threads;
    for (int w = 0; w < T; ++w) threads.emplace_back(worker, w);
    for (auto& th : threads) th.join();
  }
  if (failure == kCancelledMessage) return Error{ErrorCode::kCancelled, failure};
  if (!failure.empty()) return Error::solver(failure);
  if (stats) {
    stats->factorization_seconds = 0;
    stats->factorizations = 0;
    for (double s : fact_seconds) stats->factorization_seconds += s;
    for (int f : worker_factorizations) stats->factorizations += f;
  }
  return ok_status();
}

Result<TrajectoryJacobians> trajectory_sensitivities(const std::shared_ptr<const Model>& model_ptr,
                                                     const Trajectory& tr, const ControlParameterization& param,
                                                     const SensitivityOptions& options) {
  const auto t0 = Clock::now();
  const Model& m = *model_ptr;
  const int K = tr.steps();
  if (tr.ok() && K != param.steps())
    return Error::invalid("trajectory has " + std::to_string(K) + " steps, the parameterization " +
                          std::to_string(param.steps()));
  const int P = param.num_parameters(), C = static_cast<int>(m.cables.size());

  TrajectoryJacobians out;
  out.com.resize(K);
  out.gamma.resize(K);
  out.heading.resize(K);
  out.up.resize(K);
  const Eigen::VectorXd com_weights = m.node_mass / m.node_mass.sum();
  const Eigen::VectorXd up_weights = up_vector_weights(m);

  RecurrenceInputs in;
  in.columns = P;
  // B_k S_k: the controls of step k through the parameterization
  in.direct = [&](int k, const StepProblem&, const Eigen::VectorXd&, const StepCouplings& c) -> Eigen::MatrixXd {
    return c.d_grad_d_controls * param.jacobian(k);
  };
  // projections the objective needs: COM, cable deformations, heading, up axis (each worker writes its own steps)
  in.on_state = [&](int k, const Eigen::MatrixXd& Xk) {
    const Eigen::VectorXd& xk = tr.states[k];
    const Eigen::MatrixXd& Sk = param.jacobian(k);
    Eigen::MatrixXd dcom = Eigen::MatrixXd::Zero(3, P), dup = Eigen::MatrixXd::Zero(3, P);
    for (int i = 0; i < m.num_nodes(); ++i) {
      dcom += com_weights[i] * Xk.middleRows<3>(3 * i);
      dup += up_weights[i] * Xk.middleRows<3>(3 * i);
    }
    Eigen::MatrixXd length_gradients;
    cable_gradient_tension_derivative(m, xk, length_gradients);
    Eigen::MatrixXd dgamma = length_gradients.transpose() * Xk;  // dL/dz
    if (tr.mode == ControlMode::kContraction)
      for (int c = 0; c < C; ++c)
        if (m.cables[c].motor >= 0) dgamma.row(c) += Sk.row(m.cables[c].motor);  // Gamma = L - alpha0 + u
    out.com[k - 1] = std::move(dcom);
    out.up[k - 1] = std::move(dup);
    out.gamma[k - 1] = std::move(dgamma);
    out.heading[k - 1] = heading_angle_gradient(m, xk).transpose() * Xk;
  };
  RecurrenceStats stats;
  if (auto st = solve_sensitivity_recurrence(m, tr, in, options, &stats); !st) return st.error();
  out.factorization_seconds = stats.factorization_seconds;
  out.factorizations = stats.factorizations;
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace sinew
