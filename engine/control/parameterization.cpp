#include "control/parameterization.hpp"

#include <cassert>
#include <cmath>
#include <limits>

#include "energy/cable.hpp"

namespace sinew {

ControlParameterization::ControlParameterization(const Model& model, const GaitTiming& timing, bool symmetric)
    : timing_(timing), symmetric_(symmetric), motors_(model.num_motors()) {
  assert(timing.keyframes >= 1 && timing.cycle_steps >= 1 && timing.prep_steps >= 0);
  for (const auto& m : model.motors) motor_names_.push_back(m.name);
  // with symmetry, of each mirror pair the lower-indexed motor owns the keyframes
  source_.resize(motors_);
  shift_.assign(motors_, 0.0);
  for (int m = 0; m < motors_; ++m) {
    const int mirror = model.motors[m].mirror;
    if (symmetric && mirror >= 0 && mirror < m) {
      source_[m] = mirror;
      shift_[m] = 0.5 * timing.cycle_steps;
    } else {
      source_[m] = m;
    }
  }
  std::vector<int> first_param(motors_, -1);
  for (int m = 0; m < motors_; ++m) {
    if (source_[m] != m) continue;
    first_param[m] = static_cast<int>(owner_.size());
    for (int j = 0; j < timing.keyframes; ++j) {
      owner_.push_back(m);
      keyframe_.push_back(j);
    }
  }
  const int P = num_parameters();
  lower_.resize(P);
  upper_.resize(P);
  for (int p = 0; p < P; ++p) {
    // a parameter drives its owner and (with symmetry) the mirror: both motors' bounds apply
    const MotorModel& a = model.motors[owner_[p]];
    double lo = a.min_contraction, hi = a.max_contraction;
    for (int m = 0; m < motors_; ++m)
      if (source_[m] == owner_[p]) {
        lo = std::max(lo, model.motors[m].min_contraction);
        hi = std::min(hi, model.motors[m].max_contraction);
      }
    lower_[p] = lo;
    upper_[p] = hi;
  }
  S_.assign(timing.total_steps(), Eigen::MatrixXd::Zero(motors_, P));
  for (int k = 1; k <= timing.total_steps(); ++k)
    for (int m = 0; m < motors_; ++m) {
      const Eigen::VectorXd w = spline_weights(k, shift_[m]);
      S_[k - 1].block(m, first_param[source_[m]], 1, timing.keyframes) = w.transpose();
    }
}

Eigen::VectorXd ControlParameterization::spline_weights(int k, double shift) const {
  const int n = timing_.keyframes;
  const double seg = static_cast<double>(timing_.cycle_steps) / n;
  // weights of the periodic spline at cycle position t (in steps, any real)
  auto cycle_weights = [&](double t) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
    double pos = std::fmod(t / seg, static_cast<double>(n));
    if (pos < 0) pos += n;
    int j = static_cast<int>(std::floor(pos));
    if (j >= n) j = n - 1;
    const double s = pos - j, hs = hermite_blend(s);
    w[j] += 1 - hs;
    w[(j + 1) % n] += hs;
    return w;
  };
  if (k <= timing_.prep_steps) {
    // one segment from the rest value 0 to the cycle's value at its start
    const double s = static_cast<double>(k) / timing_.prep_steps;
    return hermite_blend(s) * cycle_weights(shift);
  }
  return cycle_weights(static_cast<double>(k - timing_.prep_steps) + shift);
}

void ControlParameterization::set_uniform_bounds(double lower, double upper) {
  lower_.setConstant(num_parameters(), lower);
  upper_.setConstant(num_parameters(), upper);
}

Eigen::MatrixXd ControlParameterization::controls(const Eigen::VectorXd& z) const {
  assert(z.size() == num_parameters());
  Eigen::MatrixXd U(steps(), motors_);
  for (int k = 1; k <= steps(); ++k) U.row(k - 1) = (S_[k - 1] * z).transpose();
  return U;
}

std::string ControlParameterization::parameter_name(int p) const {
  return motor_names_[owner_[p]] + "[" + std::to_string(keyframe_[p]) + "]";
}

Eigen::VectorXd ControlParameterization::parameters_from_keyframes(const Eigen::MatrixXd& kf) const {
  assert(kf.rows() == motors_ && kf.cols() == timing_.keyframes);
  Eigen::VectorXd z(num_parameters());
  for (int p = 0; p < num_parameters(); ++p) z[p] = kf(owner_[p], keyframe_[p]);
  return z;
}

Eigen::MatrixXd ControlParameterization::keyframes(const Eigen::VectorXd& z) const {
  // each motor's own cycle sampled at its keyframe times
  const int n = timing_.keyframes;
  const double seg = static_cast<double>(timing_.cycle_steps) / n;
  Eigen::MatrixXd kf(motors_, n);
  for (int m = 0; m < motors_; ++m)
    for (int j = 0; j < n; ++j) {
      // value of motor m at cycle position j * seg: its source's spline shifted
      const double t = j * seg + shift_[m];
      double pos = std::fmod(t / seg, static_cast<double>(n));
      if (pos < 0) pos += n;
      int a = static_cast<int>(std::floor(pos + 1e-12)) % n;
      const double s = std::max(0.0, pos - std::floor(pos + 1e-12));
      const double hs = hermite_blend(s);
      double za = 0, zb = 0;
      for (int p = 0; p < num_parameters(); ++p)
        if (owner_[p] == source_[m]) {
          if (keyframe_[p] == a) za = z[p];
          if (keyframe_[p] == (a + 1) % n) zb = z[p];
        }
      kf(m, j) = za + (zb - za) * hs;
    }
  return kf;
}

Eigen::MatrixXd zero_slack_controls(const Model& model, const Eigen::MatrixXd& controls,
                                    const std::vector<Eigen::VectorXd>& states) {
  Eigen::MatrixXd post = controls;
  for (int k = 1; k <= controls.rows() && k < static_cast<int>(states.size()); ++k)
    for (int m = 0; m < model.num_motors(); ++m) {
      double slack = std::numeric_limits<double>::infinity();
      for (int c : model.motors[m].cables)
        slack = std::min(slack, std::max(0.0, -cable_deformation(model, c, states[k], controls(k - 1, m))));
      if (std::isfinite(slack)) post(k - 1, m) += slack;
    }
  return post;
}

}  // namespace sinew
