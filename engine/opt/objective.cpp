#include "opt/objective.hpp"

#include <cmath>
#include <limits>

#include "diff/adjoint.hpp"
#include "energy/cable.hpp"
#include "model/penalty.hpp"

namespace sinew {
namespace {

// COM tracking (Eq. 5): r = COM_k - target_k - rbar, O_k = r^T W r / L^2 with W = diag(w, w_y, w):
// the horizontal error weighted by com_weight, the height by com_height_weight (free by
// default: the loaded robot cannot hold its rest height, and the paper's Fig. 3 tracks
// the path from above). With a free offset, rbar is the mean horizontal error, so
// sum_k r_k = 0 horizontally: the gradient keeps its per-step form 2 J_k^T W r_k / L^2
// (the mean's derivative multiplies sum_k r_k), and the Gauss-Newton matrix
// sum_k (J_k - Jbar)^T W (J_k - Jbar) is the per-step sum minus K Jbar^T W Jbar
// (finish_gauss_newton). Against a target faster than the design can walk, the fixed
// offset rewards leaning or lunging forward once as much as walking slowly, and
// Gauss-Newton from a slow walk finds a lean; the free one ranks sustained locomotion.
class ComTracking final : public ObjectiveTerm {
 public:
  const char* name() const override { return "com"; }
  bool active(const GaitSettings& g) const override { return g.com_weight > 0 || g.com_height_weight > 0; }
  double value(const ObjectiveInputs& in, int k) const override {
    const Eigen::Vector3d r = residual(in, k);
    return r.dot(weights(in).cwiseProduct(r)) / length2(in);
  }
  // grad 2 J^T W r / L^2, Gauss-Newton 2 J^T W J / L^2
  void add_gauss_newton(const ObjectiveInputs& in, int k, const TrajectoryJacobians& jac, Eigen::VectorXd& grad,
                        Eigen::MatrixXd& H) const override {
    const Eigen::Vector3d W = (2 / length2(in)) * weights(in);
    const Eigen::MatrixXd& J = jac.com[k - 1];
    grad.noalias() += J.transpose() * W.cwiseProduct(residual(in, k));
    H.noalias() += J.transpose() * W.asDiagonal() * J;
  }
  void finish_gauss_newton(const ObjectiveInputs& in, const TrajectoryJacobians& jac, Eigen::VectorXd&,
                           Eigen::MatrixXd& H) const override {
    if (!in.gait.com_offset_free) return;
    const int K = in.trajectory.steps();
    if (K < 1) return;
    Eigen::MatrixXd Jbar = Eigen::MatrixXd::Zero(3, jac.com[0].cols());
    for (int k = 1; k <= K; ++k) Jbar += jac.com[k - 1] / K;
    Jbar.row(1).setZero();  // the height has no offset
    const Eigen::Vector3d W = (2 / length2(in)) * weights(in);
    H.noalias() -= K * (Jbar.transpose() * W.asDiagonal() * Jbar);
  }
  // dO/dx_i = 2 W r w_i / L^2, with dCOM/dx_i = w_i I (w_i the node's mass fraction)
  void add_partials(const ObjectiveInputs& in, int k, Eigen::VectorXd& dx, Eigen::VectorXd&) const override {
    const Model& m = in.model;
    const Eigen::Vector3d r = (2 / length2(in)) * weights(in).cwiseProduct(residual(in, k));
    const double total = m.node_mass.sum();
    for (int i = 0; i < m.num_nodes(); ++i) dx.segment<3>(3 * i) += (m.node_mass[i] / total) * r;
  }

 private:
  static Eigen::Vector3d weights(const ObjectiveInputs& in) {
    return Eigen::Vector3d(in.gait.com_weight, in.gait.com_height_weight, in.gait.com_weight);
  }
  static double length2(const ObjectiveInputs& in) { return in.model.body_length * in.model.body_length; }
  static Eigen::Vector3d residual(const ObjectiveInputs& in, int k) {
    return center_of_mass(in.model, in.trajectory.states[k]) - in.targets[k - 1] - in.com_offset;
  }
};

// heading tracking: O_k = w_heading e_k^2, e_k = psi_k - psi^_k wrapped to (-pi, pi], with
// psi the body's heading (heading_angle, model.hpp) and psi^ the direction of the target
// path's tangent (0, the rest orientation, until the target first moves). The COM term
// alone lets a robot crab along a curved path without turning; this one asks it to face
// where it goes. Weight 1 by default: an error of 1 rad counts as one body length of COM
// error (0 gives the paper's objective, which tracks the COM only).
class HeadingTracking final : public ObjectiveTerm {
 public:
  const char* name() const override { return "heading"; }
  bool active(const GaitSettings& g) const override { return g.heading_weight > 0; }
  double value(const ObjectiveInputs& in, int k) const override {
    const double e = error(in, k, heading_angle(in.model, in.trajectory.states[k]));
    return in.gait.heading_weight * e * e;
  }
  void add_gauss_newton(const ObjectiveInputs& in, int k, const TrajectoryJacobians& jac, Eigen::VectorXd& grad,
                        Eigen::MatrixXd& H) const override {
    const double w = 2 * in.gait.heading_weight;
    const Eigen::RowVectorXd& J = jac.heading[k - 1];
    grad.noalias() += w * error(in, k, heading_angle(in.model, in.trajectory.states[k])) * J.transpose();
    H.noalias() += w * J.transpose() * J;
  }
  void add_partials(const ObjectiveInputs& in, int k, Eigen::VectorXd& dx, Eigen::VectorXd&) const override {
    const Eigen::VectorXd& x = in.trajectory.states[k];
    dx.noalias() += 2 * in.gait.heading_weight * error(in, k, heading_angle(in.model, x)) * heading_angle_gradient(in.model, x);
  }

  // the target path's direction at step k: its last move up to k (0 before it moves)
  static double target_heading(const std::vector<Eigen::Vector3d>& targets, int k) {
    for (int j = k - 1; j >= 1; --j) {
      const Eigen::Vector3d d = targets[j] - targets[j - 1];
      if (std::hypot(d.x(), d.z()) > 1e-12) return std::atan2(d.z(), d.x());
    }
    return 0;
  }

 private:
  static double error(const ObjectiveInputs& in, int k, double psi) {
    return std::remainder(psi - target_heading(in.targets, k), 2 * M_PI);
  }
};

// upright: O_k = w_tilt max(0, l_k - l_max)^2, with the lean l = 1 - u_y/|u| (1 - cos tilt) of
// the body's up axis u (up_vector, model.hpp: linear in the positions) and l_max that of the
// gait's max_tilt_deg. Zero while the body leans less than the bound, so a gait that stays up
// is untouched; a motion that falls over (the best a design that cannot walk may find: the
// COM moves forward as it topples) counts against the objective and in discovery's ranking.
class UprightBound final : public ObjectiveTerm {
 public:
  const char* name() const override { return "upright"; }
  bool active(const GaitSettings& g) const override { return g.tilt_weight > 0 && g.max_tilt_deg < 180; }
  double value(const ObjectiveInputs& in, int k) const override {
    const double e = excess(in, up_vector(in.model, in.trajectory.states[k]));
    return in.gait.tilt_weight * e * e;
  }
  void add_gauss_newton(const ObjectiveInputs& in, int k, const TrajectoryJacobians& jac, Eigen::VectorXd& grad,
                        Eigen::MatrixXd& H) const override {
    const Eigen::Vector3d u = up_vector(in.model, in.trajectory.states[k]);
    const double e = excess(in, u);
    if (e <= 0) return;
    const Eigen::RowVectorXd J = lean_gradient(u).transpose() * jac.up[k - 1];
    const double w = 2 * in.gait.tilt_weight;
    grad.noalias() += w * e * J.transpose();
    H.noalias() += w * J.transpose() * J;
  }
  // dO/dx_i = 2 w e dl/du a_i (du/dx_i = a_i I)
  void add_partials(const ObjectiveInputs& in, int k, Eigen::VectorXd& dx, Eigen::VectorXd&) const override {
    const Eigen::VectorXd a = up_vector_weights(in.model);
    const Eigen::Vector3d u = up_vector(a, in.trajectory.states[k]);
    const double e = excess(in, u);
    if (e <= 0) return;
    const Eigen::Vector3d g = 2 * in.gait.tilt_weight * e * lean_gradient(u);
    for (Eigen::Index i = 0; i < a.size(); ++i) dx.segment<3>(3 * i) += a[i] * g;
  }

 private:
  static double excess(const ObjectiveInputs& in, const Eigen::Vector3d& u) {
    const double n = u.norm();
    if (!(n > 0)) return 0;
    const double lean = 1 - u.y() / n, bound = 1 - std::cos(in.gait.max_tilt_deg * M_PI / 180);
    return std::max(0.0, lean - bound);
  }
  // d(1 - u_y/|u|)/du = -(e_y/|u| - u_y u/|u|^3)
  static Eigen::Vector3d lean_gradient(const Eigen::Vector3d& u) {
    const double n = u.norm();
    return -(Eigen::Vector3d::UnitY() / n - u.y() * u / (n * n * n));
  }
};

// the slack-eating regularizer (Eq. 13): O_k = w sum_c Q(eps - Gamma_kc), with Q fully
// engaged (stiffness 1/eps^2, scale-free) once the cable is eps slack
class SlackRegularizer final : public ObjectiveTerm {
 public:
  const char* name() const override { return "slack"; }
  bool active(const GaitSettings& g) const override {
    return g.mode == ControlMode::kContraction && g.slack_weight > 0;
  }
  double value(const ObjectiveInputs& in, int k) const override {
    const OneSidedQuadratic Q = penalty(in.gait);
    double v = 0;
    for (int c = 0; c < num_cables(in); ++c) v += in.gait.slack_weight * Q.value(argument(in, k, c));
    return v;
  }
  // grad -w Q' dGamma/dz, generalized Gauss-Newton w Q'' dGamma^T dGamma
  void add_gauss_newton(const ObjectiveInputs& in, int k, const TrajectoryJacobians& jac, Eigen::VectorXd& grad,
                        Eigen::MatrixXd& H) const override {
    const OneSidedQuadratic Q = penalty(in.gait);
    const double w = in.gait.slack_weight;
    for (int c = 0; c < num_cables(in); ++c) {
      const double a = argument(in, k, c);
      const double q1 = Q.first(a), q2 = Q.second(a);
      if (q1 == 0 && q2 == 0) continue;
      const Eigen::RowVectorXd dG = jac.gamma[k - 1].row(c);
      grad.noalias() -= w * q1 * dG.transpose();
      H.noalias() += w * q2 * dG.transpose() * dG;
    }
  }
  // Gamma = L(x) - alpha0 + u: dO/dx = -w Q' dL/dx, dO/du = -w Q'
  void add_partials(const ObjectiveInputs& in, int k, Eigen::VectorXd& dx, Eigen::VectorXd& du) const override {
    const OneSidedQuadratic Q = penalty(in.gait);
    const double w = in.gait.slack_weight;
    Eigen::MatrixXd length_grads;
    bool have_grads = false;
    for (int c = 0; c < num_cables(in); ++c) {
      const double q1 = Q.first(argument(in, k, c));
      if (q1 == 0) continue;
      if (!have_grads) {
        cable_gradient_tension_derivative(in.model, in.trajectory.states[k], length_grads);  // dL_c/dx
        have_grads = true;
      }
      dx.noalias() -= w * q1 * length_grads.col(c);
      const int motor = in.model.cables[c].motor;
      if (motor >= 0) du[motor] -= w * q1;
    }
  }

 private:
  static int num_cables(const ObjectiveInputs& in) { return static_cast<int>(in.model.cables.size()); }
  static OneSidedQuadratic penalty(const GaitSettings& g) {
    OneSidedQuadratic q;
    q.stiffness = 1.0 / (g.slack_epsilon * g.slack_epsilon + 1e-30);
    q.delta = g.slack_epsilon;
    return q;
  }
  // eps - Gamma_kc
  static double argument(const ObjectiveInputs& in, int k, int c) {
    const int motor = in.model.cables[c].motor;
    const double u = motor >= 0 ? in.trajectory.controls(k - 1, motor) : 0.0;
    return in.gait.slack_epsilon - cable_deformation(in.model, c, in.trajectory.states[k], u);
  }
};

}  // namespace

const std::vector<const ObjectiveTerm*>& objective_terms() {
  static const ComTracking com;
  static const HeadingTracking heading;
  static const UprightBound upright;
  static const SlackRegularizer slack;
  static const std::vector<const ObjectiveTerm*> terms = {&com, &heading, &upright, &slack};
  return terms;
}

Eigen::Vector3d com_offset(const Model& m, const Trajectory& tr, const std::vector<Eigen::Vector3d>& targets,
                           const GaitSettings& g) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int K = tr.steps();
  if (!g.com_offset_free || K < 1) return mean;
  for (int k = 1; k <= K; ++k) mean += (center_of_mass(m, tr.states[k]) - targets[k - 1]) / K;
  mean.y() = 0;
  return mean;
}

double ObjectiveValue::term(const std::string& name) const {
  for (const auto& t : terms)
    if (t.name == name) return t.value;
  return 0;
}

ObjectiveValue evaluate_objective(const Model& m, const Trajectory& tr, const std::vector<Eigen::Vector3d>& targets,
                                  const GaitSettings& g) {
  ObjectiveValue v;
  if (!tr.ok()) {
    v.total = v.com = std::numeric_limits<double>::infinity();
    return v;
  }
  const ObjectiveInputs in{m, tr, targets, g, com_offset(m, tr, targets, g)};
  for (const ObjectiveTerm* term : objective_terms()) {
    if (!term->active(g)) continue;
    double sum = 0;
    for (int k = 1; k <= tr.steps(); ++k) sum += term->value(in, k);
    v.terms.push_back({term->name(), sum});
    v.total += sum;
  }
  v.com = v.term("com");
  v.slack = v.term("slack");
  if (!std::isfinite(v.total)) v.total = std::numeric_limits<double>::infinity();
  return v;
}

void objective_derivatives(const Model& m, const Trajectory& tr, const TrajectoryJacobians& jac,
                           const std::vector<Eigen::Vector3d>& targets, const GaitSettings& g, Eigen::VectorXd& grad,
                           Eigen::MatrixXd& H) {
  const int P = static_cast<int>(jac.com[0].cols());
  grad.setZero(P);
  H.setZero(P, P);
  const ObjectiveInputs in{m, tr, targets, g, com_offset(m, tr, targets, g)};
  for (int k = 1; k <= tr.steps(); ++k)
    for (const ObjectiveTerm* term : objective_terms())
      if (term->active(g)) term->add_gauss_newton(in, k, jac, grad, H);
  for (const ObjectiveTerm* term : objective_terms())
    if (term->active(g)) term->finish_gauss_newton(in, jac, grad, H);
}

Result<Eigen::VectorXd> objective_adjoint_gradient(const std::shared_ptr<const Model>& model, const Trajectory& tr,
                                                   const ControlParameterization& param,
                                                   const std::vector<Eigen::Vector3d>& targets, const GaitSettings& g) {
  const ObjectiveInputs in{*model, tr, targets, g, com_offset(*model, tr, targets, g)};
  ObjectivePartials partials;
  partials.at_step = [&](int k, Eigen::VectorXd& dx, Eigen::VectorXd& du) {
    for (const ObjectiveTerm* term : objective_terms())
      if (term->active(g)) term->add_partials(in, k, dx, du);
  };
  return adjoint_gradient(model, tr, param, partials);
}

}  // namespace sinew
