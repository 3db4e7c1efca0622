#pragma once
// The control parameterization of paper III-B: a control trajectory
//   u = (u_prep, u_cycle, u_cycle)
// per motor, each motor's cycle a periodic zero-tangent cubic Hermite spline
// through equally spaced keyframes, the preparatory phase one Hermite segment
// from the rest value 0 to the cycle's first value. Bilateral symmetry makes a
// motor follow its mirror partner half a period later. u is linear in the
// keyframe vector z: u = S z with a constant S, so du/dz = S exactly and
// (zero tangents) bounds on u are bounds on z.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"
#include "spec/gait_spec.hpp"  // GaitTiming

namespace sinew {

// h(s) = 3 s^2 - 2 s^3: the zero-tangent cubic Hermite blend on [0, 1]
inline double hermite_blend(double s) { return s * s * (3 - 2 * s); }

class ControlParameterization {
 public:
  ControlParameterization(const Model& model, const GaitTiming& timing, bool symmetric);

  int num_parameters() const { return static_cast<int>(owner_.size()); }
  int num_motors() const { return motors_; }
  int steps() const { return timing_.total_steps(); }
  const GaitTiming& timing() const { return timing_; }
  bool symmetric() const { return symmetric_; }

  // controls per step: K by #motors (row k-1 drives step k)
  Eigen::MatrixXd controls(const Eigen::VectorXd& z) const;
  // d u_k / d z for step k (1-based): #motors by #parameters
  const Eigen::MatrixXd& jacobian(int step) const { return S_[step - 1]; }

  // bounds on z from the motors' contraction bounds (or [0, tau_max] in tension mode)
  Eigen::VectorXd lower_bounds() const { return lower_; }
  Eigen::VectorXd upper_bounds() const { return upper_; }
  // replaces the bounds of every parameter (tension control: [0, tau_max])
  void set_uniform_bounds(double lower, double upper);

  // which motor and keyframe parameter p sets
  int parameter_motor(int p) const { return owner_[p]; }
  int parameter_keyframe(int p) const { return keyframe_[p]; }
  std::string parameter_name(int p) const;

  // z that reproduces given per-motor keyframes (#motors by keyframes), e.g. a warm start
  // from a symmetric result into an asymmetric parameterization
  Eigen::VectorXd parameters_from_keyframes(const Eigen::MatrixXd& keyframes) const;
  // per-motor keyframes (#motors by keyframes) that z describes
  Eigen::MatrixXd keyframes(const Eigen::VectorXd& z) const;

 private:
  // weights of the keyframes of one motor's own spline for its value at step k,
  // with a time shift in steps (half a cycle for a mirrored motor)
  Eigen::VectorXd spline_weights(int step, double shift) const;

  GaitTiming timing_;
  bool symmetric_;
  int motors_;
  std::vector<int> owner_, keyframe_;   // per parameter
  std::vector<std::string> motor_names_;
  std::vector<Eigen::MatrixXd> S_;      // per step: #motors by #parameters
  Eigen::VectorXd lower_, upper_;
  // per motor: the motor whose keyframes it follows and the time shift in steps
  std::vector<int> source_;
  std::vector<double> shift_;
};

// zero-slack post-processing (paper III-B-2): u_post = u + s with s the slack
// |min(Gamma, 0)| of the motor's cables (the smaller of a tendon pair's, so no
// cable is pulled beyond taut), per step. states[k] is the state after step k.
Eigen::MatrixXd zero_slack_controls(const Model& model, const Eigen::MatrixXd& controls,
                                    const std::vector<Eigen::VectorXd>& states);

}  // namespace sinew
