#include "diff/finite_difference.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include "energy/cable.hpp"
#include "energy/contact.hpp"
#include "energy/elastic.hpp"
#include "energy/inertia.hpp"
#include "sim/step_problem.hpp"

namespace sinew {

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor) {
  return (a - b).norm() / std::max(b.norm(), floor);
}

Eigen::MatrixXd fd_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
                            double eps, const std::vector<int>& coords_in) {
  std::vector<int> coords = coords_in;
  if (coords.empty()) {
    coords.resize(x.size());
    std::iota(coords.begin(), coords.end(), 0);
  }
  Eigen::MatrixXd J;
  Eigen::VectorXd xp = x;
  for (size_t c = 0; c < coords.size(); ++c) {
    const int i = coords[c];
    xp[i] = x[i] + eps;
    const Eigen::VectorXd fp = f(xp);
    xp[i] = x[i] - eps;
    const Eigen::VectorXd fm = f(xp);
    xp[i] = x[i];
    if (J.size() == 0) J.resize(fp.size(), static_cast<Eigen::Index>(coords.size()));
    J.col(c) = (fp - fm) / (2 * eps);
  }
  return J;
}

Eigen::VectorXd deformed_test_state(const Model& model, unsigned seed, double sink) {
  std::mt19937 rng(seed);
  const double scale = std::max(model.body_length, 1e-3);
  std::uniform_real_distribution<double> jitter(-0.01 * scale / 10, 0.01 * scale / 10);
  Eigen::VectorXd x = model.rest_positions();
  // squash vertically by 3% and shear slightly, then jitter every coordinate, then sink
  const double ymin = model.mesh.nodes.col(1).minCoeff();
  for (int i = 0; i < model.num_nodes(); ++i) {
    const double y = x[3 * i + 1] - ymin;
    x[3 * i + 1] = ymin + 0.97 * y;
    x[3 * i + 0] += 0.02 * y;
    for (int a = 0; a < 3; ++a) x[3 * i + a] += jitter(rng);
    x[3 * i + 1] -= sink;
  }
  return x;
}

namespace {

std::vector<int> sample_coords(int n, int max_columns, std::mt19937& rng) {
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  if (n <= max_columns) return all;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(max_columns);
  std::sort(all.begin(), all.end());
  return all;
}

// gradient by FD of a scalar on sampled coordinates, Hessian by FD of the gradient
struct ScalarTerm {
  std::string name;
  std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*, BlockMatrix*)> eval;
};

}  // namespace

std::vector<DerivativeCheck> check_all_derivatives(const Model& model, const DerivativeCheckOptions& opt) {
  std::mt19937 rng(opt.seed);
  const int n = model.num_dofs();
  const double eps = 1e-7 * std::max(model.body_length, 1e-3) / 0.1;

  const Eigen::VectorXd x = deformed_test_state(model, opt.seed, 1.0e-3);
  const Eigen::VectorXd x_prev = deformed_test_state(model, opt.seed + 1, 0.5e-3);
  const Eigen::VectorXd x_prev2 = deformed_test_state(model, opt.seed + 2, 0.2e-3);
  // controls that put every cable under tension at x (Gamma beyond the blend width)
  Eigen::VectorXd motor_u(model.num_motors()), motor_tau(model.num_motors());
  std::uniform_real_distribution<double> pull(0.004, 0.012), tau(0.1, 1.0);
  for (int m = 0; m < model.num_motors(); ++m) {
    motor_u[m] = pull(rng);
    motor_tau[m] = tau(rng);
  }
  const Eigen::VectorXd cable_u = cable_values_from_motors(model, motor_u);
  const Eigen::VectorXd cable_tau = cable_values_from_motors(model, motor_tau);

  std::vector<ScalarTerm> terms = {
      {"elastic", [&](const Eigen::VectorXd& q, Eigen::VectorXd* g, BlockMatrix* H) { return elastic_energy(model, q, g, H); }},
      {"cable", [&](const Eigen::VectorXd& q, Eigen::VectorXd* g, BlockMatrix* H) { return cable_energy(model, q, cable_u, g, H); }},
      {"cable tension", [&](const Eigen::VectorXd& q, Eigen::VectorXd* g, BlockMatrix* H) { return cable_tension_energy(model, q, cable_tau, g, H); }},
      {"contact", [&](const Eigen::VectorXd& q, Eigen::VectorXd* g, BlockMatrix* H) { return contact_energy(model, q, &x_prev, g, H); }},
      {"gravity", [&](const Eigen::VectorXd& q, Eigen::VectorXd* g, BlockMatrix*) { return gravity_energy(model, q, g); }},
      {"inertia", [&](const Eigen::VectorXd& q, Eigen::VectorXd* g, BlockMatrix* H) { return inertia_energy(model, q, x_prev, x_prev2, g, H); }},
  };

  std::vector<DerivativeCheck> out;
  const std::vector<int> cols = sample_coords(n, opt.max_columns, rng);
  const std::vector<int> grad_coords = sample_coords(n, std::max(opt.max_columns * 8, 400), rng);
  for (const auto& term : terms) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    BlockMatrix H(model.pattern.get());
    term.eval(x, &g, &H);
    auto value = [&](const Eigen::VectorXd& q) { return Eigen::VectorXd::Constant(1, term.eval(q, nullptr, nullptr)); };
    auto gradient = [&](const Eigen::VectorXd& q) {
      Eigen::VectorXd gq = Eigen::VectorXd::Zero(n);
      term.eval(q, &gq, nullptr);
      return gq;
    };
    const Eigen::MatrixXd fd_g = fd_jacobian(value, x, eps, grad_coords).transpose();
    Eigen::VectorXd g_sub(grad_coords.size());
    for (size_t k = 0; k < grad_coords.size(); ++k) g_sub[k] = g[grad_coords[k]];
    out.push_back({term.name + ": gradient", relative_error(g_sub, fd_g), opt.gradient_tolerance});
    if (term.name == "gravity") continue;  // linear: no Hessian
    const Eigen::MatrixXd fd_H = fd_jacobian(gradient, x, eps, cols);
    Eigen::MatrixXd H_cols(n, cols.size());
    for (size_t k = 0; k < cols.size(); ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e[cols[k]] = 1;
      H_cols.col(k) = H.multiply(e);
    }
    out.push_back({term.name + ": hessian", relative_error(H_cols, fd_H), opt.hessian_tolerance});
  }

  // mixed derivatives of the assembled step gradient, in both control modes
  for (ControlMode mode : {ControlMode::kContraction, ControlMode::kTension}) {
    const std::string tag = mode == ControlMode::kContraction ? "step (contraction)" : "step (tension)";
    StepProblem p;
    p.model = &model;
    p.x_prev = &x_prev;
    p.x_prev2 = &x_prev2;
    p.motor_controls = mode == ControlMode::kContraction ? motor_u : motor_tau;
    p.mode = mode;
    const StepCouplings c = step_couplings(p, x);
    const double eps_u = mode == ControlMode::kContraction ? eps : 1e-6;
    auto grad_of_controls = [&](const Eigen::VectorXd& u) {
      StepProblem q = p;
      q.motor_controls = u;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      q.evaluate(x, &g, nullptr);
      return g;
    };
    if (model.num_motors() > 0)
      out.push_back({tag + ": d grad / d controls",
                     relative_error(c.d_grad_d_controls, fd_jacobian(grad_of_controls, p.motor_controls, eps_u)),
                     opt.hessian_tolerance});
    auto node_blocks_cols = [&](const NodeBlocks& B, const std::vector<int>& cs) {
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, cs.size());
      for (size_t k = 0; k < cs.size(); ++k) {
        const int node = cs[k] / 3, a = cs[k] % 3;
        M.block<3, 1>(3 * node, k) = B[node].col(a);
      }
      return M;
    };
    // columns on contact nodes, where friction couples to the previous state
    std::vector<int> prev_cols = cols;
    for (size_t k = 0; k < model.contact_nodes.size() && k < 8; ++k)
      for (int a = 0; a < 3; ++a) prev_cols.push_back(3 * model.contact_nodes[k * model.contact_nodes.size() / 8] + a);
    std::sort(prev_cols.begin(), prev_cols.end());
    prev_cols.erase(std::unique(prev_cols.begin(), prev_cols.end()), prev_cols.end());
    auto grad_of_prev = [&](const Eigen::VectorXd& xp) {
      StepProblem q = p;
      q.x_prev = &xp;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      q.evaluate(x, &g, nullptr);
      return g;
    };
    auto grad_of_prev2 = [&](const Eigen::VectorXd& xp2) {
      StepProblem q = p;
      q.x_prev2 = &xp2;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      q.evaluate(x, &g, nullptr);
      return g;
    };
    out.push_back({tag + ": d grad / d x_prev", relative_error(node_blocks_cols(c.d_grad_d_prev, prev_cols),
                                                               fd_jacobian(grad_of_prev, x_prev, eps, prev_cols)),
                   opt.hessian_tolerance});
    out.push_back({tag + ": d grad / d x_prev2", relative_error(node_blocks_cols(c.d_grad_d_prev2, cols),
                                                                fd_jacobian(grad_of_prev2, x_prev2, eps, cols)),
                   opt.hessian_tolerance});
    // the assembled Hessian
    BlockMatrix H(model.pattern.get());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    p.evaluate(x, &g, &H);
    auto grad_x = [&](const Eigen::VectorXd& q) {
      Eigen::VectorXd gq = Eigen::VectorXd::Zero(n);
      p.evaluate(q, &gq, nullptr);
      return gq;
    };
    Eigen::MatrixXd H_cols(n, cols.size());
    for (size_t k = 0; k < cols.size(); ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e[cols[k]] = 1;
      H_cols.col(k) = H.multiply(e);
    }
    out.push_back({tag + ": hessian", relative_error(H_cols, fd_jacobian(grad_x, x, eps, cols)), opt.hessian_tolerance});
  }
  return out;
}

}  // namespace sinew
