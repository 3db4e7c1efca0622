#include "sim/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace sinew {

StepProblem step_problem(const Model& model, const Trajectory& tr, int k) {
  StepProblem p;
  p.model = &model;
  p.x_prev = &tr.states[k - 1];
  p.x_prev2 = &tr.prev_of(k - 1);
  p.motor_controls = tr.controls.row(k - 1).transpose();
  p.mode = tr.mode;
  // the Coulomb law's friction is loaded by the step's own solution
  if (p.implicit_load()) p.friction_load = &tr.states[k];
  return p;
}

Trajectory rollout(Simulator& sim, const Eigen::VectorXd& x0, const Eigen::VectorXd& x_prev,
                   const Eigen::MatrixXd& controls, const RolloutOptions& options, ControlMode mode) {
  Trajectory tr;
  tr.initial_prev = x_prev;
  tr.controls = controls;
  tr.mode = mode;
  tr.states.reserve(controls.rows() + 1);
  tr.reports.reserve(controls.rows());
  tr.states.push_back(x0);
  Eigen::VectorXd x;
  for (int k = 1; k <= controls.rows(); ++k) {
    const Eigen::VectorXd u = controls.row(k - 1).transpose();
    StepReport r = sim.step(tr.states[k - 1], tr.prev_of(k - 1), u, x, mode);
    tr.states.push_back(x);
    tr.reports.push_back(r);
    if (!succeeded(r.status) && tr.failed_step < 0) tr.failed_step = k;
    if ((options.on_step && !options.on_step(k, r)) || r.status == StepStatus::kCancelled) {
      tr.cancelled = true;
      break;
    }
    if (!succeeded(r.status) && options.stop_on_failure) break;
  }
  return tr;
}

SettleResult settle(Simulator& sim, const Eigen::VectorXd& x_start, int max_steps, double velocity_tolerance,
                    const std::atomic<bool>* cancel, Trajectory* record) {
  const Model& m = sim.model();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.num_motors());
  SettleResult out;
  Eigen::VectorXd prev = x_start, cur = x_start, next;
  for (int k = 0; k < max_steps; ++k) {
    if (cancel && cancel->load()) {
      out.cancelled = true;
      break;
    }
    StepReport r = sim.step(cur, prev, zero, next);
    out.steps = k + 1;
    out.status = r.status;
    if (r.status == StepStatus::kCancelled) {
      out.cancelled = true;
      break;
    }
    if (!succeeded(r.status)) break;
    if (record) {
      record->reports.push_back(r);
      record->states.push_back(next);
    }
    double vmax = 0;
    for (int i = 0; i < m.num_nodes(); ++i)
      vmax = std::max(vmax, (next.segment<3>(3 * i) - cur.segment<3>(3 * i)).norm() / m.time_step);
    prev = cur;
    cur = next;
    out.max_speed = vmax;
    if (vmax < velocity_tolerance && k > 2) break;
  }
  out.x = cur;
  return out;
}

LoadReport load_report(const Model& m, const Eigen::VectorXd& x) {
  LoadReport r;
  r.body_mass = m.body_mass;
  r.motor_mass = m.motor_mass;
  r.youngs_modulus = m.mu * (3 * m.lambda + 2 * m.mu) / (m.lambda + m.mu);
  const Eigen::VectorXd x0 = m.rest_positions();
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < m.num_nodes(); ++i) {
    lo = std::min(lo, x0[3 * i + 1]);
    hi = std::max(hi, x0[3 * i + 1]);
  }
  // the centre of mass, not the highest node: a heavy tail tip may droop without the body falling
  const double com_rest = center_of_mass(m, x0).y();
  r.height = com_rest - lo;
  if (x.size() == x0.size()) r.sag = com_rest - center_of_mass(m, x).y();
  // the feet: boundary faces whose nodes are all near the lowest point, projected on the ground
  const double band = std::max(1e-3, 0.02 * (hi - lo));
  for (Eigen::Index f = 0; f < m.surface.rows(); ++f) {
    bool low = true;
    for (int k = 0; k < 3; ++k) low = low && x0[3 * m.surface(f, k) + 1] <= lo + band;
    if (!low) continue;
    const Eigen::Vector3d a = x0.segment<3>(3 * m.surface(f, 0)), b = x0.segment<3>(3 * m.surface(f, 1)),
                          c = x0.segment<3>(3 * m.surface(f, 2));
    r.support_area += 0.5 * std::abs((b - a).cross(c - a).y());
  }
  r.pressure = r.support_area > 0 ? m.total_mass() * m.gravity.norm() / r.support_area : 0;
  r.squash = r.youngs_modulus > 0 ? r.pressure / r.youngs_modulus : 0;
  return r;
}

}  // namespace sinew
