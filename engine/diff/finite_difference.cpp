#include "diff/finite_difference.hpp"

#include "model/compile.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include "energy/energy_term.hpp"
#include "model/compile.hpp"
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

// a 3N by #cols matrix from per-node blocks: column k is d(grad)/d(coordinate cols[k])
Eigen::MatrixXd node_block_columns(const NodeBlocks& B, const std::vector<int>& cols, int n) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) {
    const int node = cols[k] / 3, a = cols[k] % 3;
    M.block<3, 1>(3 * node, static_cast<Eigen::Index>(k)) = B[node].col(a);
  }
  return M;
}

Eigen::MatrixXd hessian_columns(const BlockMatrix& H, const std::vector<int>& cols, int n) {
  Eigen::MatrixXd out(n, static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[cols[k]] = 1;
    out.col(static_cast<Eigen::Index>(k)) = H.multiply(e);
  }
  return out;
}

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

  std::vector<DerivativeCheck> out;
  const std::vector<int> cols = sample_coords(n, opt.max_columns, rng);
  const std::vector<int> grad_coords = sample_coords(n, std::max(opt.max_columns * 8, 400), rng);
  // columns on contact nodes too, where friction couples to the previous state
  std::vector<int> prev_cols = cols;
  for (size_t k = 0; k < model.contact_nodes.size() && k < 8; ++k)
    for (int a = 0; a < 3; ++a) prev_cols.push_back(3 * model.contact_nodes[k * model.contact_nodes.size() / 8] + a);
  std::sort(prev_cols.begin(), prev_cols.end());
  prev_cols.erase(std::unique(prev_cols.begin(), prev_cols.end()), prev_cols.end());

  // every registered energy term, in a dynamic step of the first control mode it is active in
  for (const EnergyTerm* term : energy_terms()) {
    StepInputs in;
    in.model = &model;
    in.x_prev = &x_prev;
    in.x_prev2 = &x_prev2;
    bool active = false;
    for (ControlMode mode : {ControlMode::kContraction, ControlMode::kTension}) {
      in.mode = mode;
      in.cable_values = mode == ControlMode::kContraction ? cable_u : cable_tau;
      if ((active = term->active(in))) break;
    }
    if (!active) continue;  // e.g. contact on a robot without ground
    const std::string name = term->name();
    auto gradient_at = [&](const StepInputs& inputs, const Eigen::VectorXd& q) {
      Eigen::VectorXd gq = Eigen::VectorXd::Zero(n);
      term->evaluate(inputs, q, &gq, nullptr, false);
      return gq;
    };
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    BlockMatrix H(model.pattern.get());
    term->evaluate(in, x, &g, &H, false);
    auto value = [&](const Eigen::VectorXd& q) {
      return Eigen::VectorXd::Constant(1, term->evaluate(in, q, nullptr, nullptr, false));
    };
    const Eigen::MatrixXd fd_g = fd_jacobian(value, x, eps, grad_coords).transpose();
    Eigen::VectorXd g_sub(grad_coords.size());
    for (size_t k = 0; k < grad_coords.size(); ++k) g_sub[k] = g[grad_coords[k]];
    out.push_back({name + ": gradient", relative_error(g_sub, fd_g), opt.gradient_tolerance});
    if (term->has_hessian()) {
      const Eigen::MatrixXd fd_H = fd_jacobian([&](const Eigen::VectorXd& q) { return gradient_at(in, q); }, x, eps, cols);
      out.push_back({name + ": hessian", relative_error(hessian_columns(H, cols, n), fd_H), opt.hessian_tolerance});
    }
    // mixed derivatives, where the term declares them
    Eigen::MatrixXd d_controls = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(model.cables.size()));
    if (!model.cables.empty() && term->add_gradient_control_derivative(in, x, d_controls)) {
      const double eps_c = in.mode == ControlMode::kContraction ? eps : 1e-6;
      auto grad_of_cables = [&](const Eigen::VectorXd& v) {
        StepInputs q = in;
        q.cable_values = v;
        return gradient_at(q, x);
      };
      out.push_back({name + ": d grad / d controls",
                     relative_error(d_controls, fd_jacobian(grad_of_cables, in.cable_values, eps_c)),
                     opt.hessian_tolerance});
    }
    NodeBlocks d_prev(model.num_nodes(), Eigen::Matrix3d::Zero()), d_prev2 = d_prev;
    BlockMatrix coupled(model.pattern.get());
    if (term->add_gradient_prev_coupling(in, x, coupled)) {
      auto grad_of_prev = [&](const Eigen::VectorXd& xp) {
        StepInputs q = in;
        q.x_prev = &xp;
        return gradient_at(q, x);
      };
      out.push_back({name + ": d grad / d x_prev (coupling nodes)",
                     relative_error(hessian_columns(coupled, cols, n), fd_jacobian(grad_of_prev, x_prev, eps, cols)),
                     opt.hessian_tolerance});
    }
    // derivatives with respect to the model's parameters (calibration), where positive
    for (ModelParameter mp : all_parameters()) {
      const double v = model_parameter(model, mp);
      if (!(v > 0)) continue;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      if (!term->add_gradient_parameter_derivative(in, x, mp, d)) continue;
      const double hp = 1e-6 * v;
      auto grad_at_parameter = [&](double value) {
        Model copy = model;
        set_model_parameter(copy, mp, value);
        StepInputs q = in;
        q.model = &copy;
        Eigen::VectorXd gq = Eigen::VectorXd::Zero(n);
        term->evaluate(q, x, &gq, nullptr, false);
        return gq;
      };
      const Eigen::VectorXd fd = (grad_at_parameter(v + hp) - grad_at_parameter(v - hp)) / (2 * hp);
      out.push_back({name + ": d grad / d " + parameter_name(mp), relative_error(d, fd), opt.hessian_tolerance});
    }
    if (term->add_gradient_prev_derivatives(in, x, d_prev, d_prev2)) {
      auto grad_of_prev = [&](const Eigen::VectorXd& xp) {
        StepInputs q = in;
        q.x_prev = &xp;
        return gradient_at(q, x);
      };
      auto grad_of_prev2 = [&](const Eigen::VectorXd& xp2) {
        StepInputs q = in;
        q.x_prev2 = &xp2;
        return gradient_at(q, x);
      };
      out.push_back({name + ": d grad / d x_prev", relative_error(node_block_columns(d_prev, prev_cols, n),
                                                                 fd_jacobian(grad_of_prev, x_prev, eps, prev_cols)),
                     opt.hessian_tolerance});
      out.push_back({name + ": d grad / d x_prev2", relative_error(node_block_columns(d_prev2, cols, n),
                                                                  fd_jacobian(grad_of_prev2, x_prev2, eps, cols)),
                     opt.hessian_tolerance});
    }
    // loaded by other positions than the previous state's (the Coulomb law's implicit load):
    // the derivative in those positions, and the previous state's without the load's part
    {
      const Eigen::VectorXd x_load = x;
      StepInputs loaded = in;
      loaded.friction_load = &x_load;
      NodeBlocks d_load(model.num_nodes(), Eigen::Matrix3d::Zero());
      if (term->add_gradient_load_derivatives(loaded, x, d_load)) {
        auto grad_of_load = [&](const Eigen::VectorXd& xl) {
          StepInputs q = loaded;
          q.friction_load = &xl;
          return gradient_at(q, x);
        };
        out.push_back({name + ": d grad / d x_load", relative_error(node_block_columns(d_load, prev_cols, n),
                                                                   fd_jacobian(grad_of_load, x_load, eps, prev_cols)),
                       opt.hessian_tolerance});
        NodeBlocks lp(model.num_nodes(), Eigen::Matrix3d::Zero()), lp2 = lp;
        if (term->add_gradient_prev_derivatives(loaded, x, lp, lp2)) {
          auto grad_of_prev = [&](const Eigen::VectorXd& xp) {
            StepInputs q = loaded;
            q.x_prev = &xp;
            return gradient_at(q, x);
          };
          out.push_back({name + ": d grad / d x_prev (loaded by x_load)",
                         relative_error(node_block_columns(lp, prev_cols, n), fd_jacobian(grad_of_prev, x_prev, eps, prev_cols)),
                         opt.hessian_tolerance});
        }
      }
    }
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
    {
      // (d grad / d x_prev) applied to unit columns: node blocks and couplings across nodes
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(prev_cols.size()));
      for (size_t k = 0; k < prev_cols.size(); ++k) E(prev_cols[k], static_cast<Eigen::Index>(k)) = 1;
      out.push_back({tag + ": d grad / d x_prev", relative_error(c.prev_product(E), fd_jacobian(grad_of_prev, x_prev, eps, prev_cols)),
                     opt.hessian_tolerance});
    }
    out.push_back({tag + ": d grad / d x_prev2", relative_error(node_block_columns(c.d_grad_d_prev2, cols, n),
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
    out.push_back({tag + ": hessian", relative_error(hessian_columns(H, cols, n), fd_jacobian(grad_x, x, eps, cols)),
                   opt.hessian_tolerance});
    // the step's total Jacobian where the friction's load is the solution itself (the
    // Coulomb law): the Hessian plus d_grad_d_load, against grad Phi(x; load = x)
    if (p.implicit_load()) {
      StepProblem loaded = p;
      loaded.friction_load = &x;
      const StepCouplings lc = step_couplings(loaded, x);
      auto grad_self_loaded = [&](const Eigen::VectorXd& q) {
        StepProblem r = p;
        r.friction_load = &q;
        Eigen::VectorXd gq = Eigen::VectorXd::Zero(n);
        r.evaluate(q, &gq, nullptr);
        return gq;
      };
      BlockMatrix HL(model.pattern.get());
      loaded.evaluate(x, nullptr, &HL);
      Eigen::MatrixXd J = hessian_columns(HL, prev_cols, n);
      if (!lc.d_grad_d_load.empty()) J += node_block_columns(lc.d_grad_d_load, prev_cols, n);
      out.push_back({tag + ": step Jacobian with its own load", relative_error(J, fd_jacobian(grad_self_loaded, x, eps, prev_cols)),
                     opt.hessian_tolerance});
    }
  }
  return out;
}

}  // namespace sinew
