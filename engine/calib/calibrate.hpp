#pragma once
// Calibration: fit model parameters (material, damping, friction, ...) so that the
// simulated markers follow a tracked trajectory under the controls that were played.
// Levenberg-Marquardt on log-parameters within bounds, on the sum of squared marker
// errors, with exact trajectory sensitivities with respect to the parameters
// (diff/parameter_sensitivity.hpp): the settling from the rest shape and the played
// rollout are both differentiated.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/tracking.hpp"
#include "common/field.hpp"
#include "common/result.hpp"
#include "model/parameters.hpp"
#include "mesh/mesh.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

// the fitted parameters, their names, fields, bounds and values: the rows of model/parameters.hpp

// how the tracking frame maps to the robot's: p_robot = rotation * p_track + translation
struct RigidAlignment {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_m = 0;      // residual of the fit over the frames it used [m]
};

struct CalibrationOptions {
  std::vector<ModelParameter> fit;   // what to fit (at least one)
  bool align_rigid = false;          // fit a rigid transform from the tracking frame first
  double time_offset = 0;            // [s]: tracking time t is simulation time t - time_offset
  int max_iterations = 20;
  int threads = 2;                   // sensitivity workers
  double relative_tolerance = 1e-5;  // stop when the objective decreases by less than this, relatively,
  double step_tolerance = 1e-3;      // ... or no parameter changes by more than this factor - 1 (0.1%)
  const std::atomic<bool>* cancel = nullptr;
};

struct CalibrationIteration {
  int iteration = 0;
  double objective = 0;              // 1/2 sum of squared marker errors [m^2]
  double rms_error_m = 0;
  std::vector<double> values;        // per fitted parameter, in options.fit order
  double damping = 0;                // Levenberg-Marquardt damping used for the step that led here
  double seconds = 0;                // since the start
  bool operator==(const CalibrationIteration&) const = default;
};

struct ParameterFit {
  ModelParameter parameter;
  std::string name, field, unit;
  double initial = 0, value = 0;
  double std_error = 0;              // from the Gauss-Newton Jacobian (sigma^2 (J^T J)^-1)
  bool identifiable = true;          // false: the data do not determine it (a flat direction)
  std::string note;                  // why not, or that it sits on a bound
};

struct MarkerError {
  std::string name;
  double rms_before_m = 0, rms_after_m = 0;
  int observations = 0;
  bool operator==(const MarkerError&) const = default;
};

// an iteration and a marker's error are stored as they are, in the calibration file
// (calib/calibration_file.hpp)
template <class V, FieldsOf<CalibrationIteration> T>
void visit_fields(V& v, T& c) {
  v(Field("iteration").ge(0), c.iteration);
  v(Field("objective").in("m^2").about("1/2 the sum of squared marker errors").ge(0), c.objective);
  v(Field("rms_error_m").in("m").ge(0), c.rms_error_m);
  v(Field("values").about("per fitted parameter, in the order of \"parameters\""), c.values);
  v(Field("damping").about("the Levenberg-Marquardt damping of the step that led here").ge(0), c.damping);
  v(Field("seconds").in("s").about("since the start").ge(0), c.seconds);
}
template <class V, FieldsOf<MarkerError> T>
void visit_fields(V& v, T& m) {
  v(Field("name").required().nonempty(), m.name);
  v(Field("rms_before_m").in("m").ge(0), m.rms_before_m);
  v(Field("rms_after_m").in("m").ge(0), m.rms_after_m);
  v(Field("observations").ge(0), m.observations);
}

struct CalibrationReport {
  std::vector<ParameterFit> parameters;
  std::vector<CalibrationIteration> iterations;
  std::vector<MarkerError> markers;
  double rms_error_before_m = 0, rms_error_after_m = 0;
  int observations = 0;              // (frame, marker) pairs compared
  int settle_steps = 0;              // settling before the played controls (at the fitted values)
  std::optional<RigidAlignment> alignment;
  double time_offset = 0;
  std::string stop_reason;
  std::vector<std::string> warnings;  // robot markers the tracking lacks (and the reverse), frames outside the rollout, ...
  bool cancelled = false;
  double seconds = 0;
  // the marker error over time, before and after (per compared frame): for the plot
  std::vector<double> frame_times, frame_rms_before_m, frame_rms_after_m;
};

// spec: the robot (its markers name the tracked ones); mesh: its tet mesh (load_body_mesh);
// controls: K by #motors, the contractions that were played, one row per simulation step
// from the settled rest state. Errors: markers that do not match (names which), tracking
// frames outside the simulated time, a rollout that does not simulate.
Result<CalibrationReport> calibrate(const RobotSpec& spec, const TetMesh& mesh, const Eigen::MatrixXd& controls,
                                    const TrackingData& tracking, const CalibrationOptions& options,
                                    const std::function<void(const CalibrationIteration&)>& on_iteration = {});

// the spec with the fitted values written in (nothing else changes)
RobotSpec apply_calibration(const RobotSpec& spec, const CalibrationReport& report);

// the simulated markers per step and their derivatives with respect to log(parameters):
// settling from the rest shape, then the controls from the settled state at rest
struct MarkerTrajectory {
  Eigen::MatrixXd markers;                // (K + 1) by 3 * #markers [m]; row 0: the settled state
  std::vector<Eigen::MatrixXd> jacobian;  // K + 1 entries, 3 * #markers by #wrt: d markers / d log(p)
  int settle_steps = 0;
};
Result<MarkerTrajectory> marker_trajectory(const RobotSpec& spec, const TetMesh& mesh, const Eigen::MatrixXd& controls,
                                           const std::vector<ModelParameter>& wrt, int threads = 2);

// the simulated markers' positions per step (rows: steps 0..K, where 0 is the settled rest
// state; columns 3 * #markers) under the controls: what the editor draws beside tracking
Result<Eigen::MatrixXd> simulate_markers(const RobotSpec& spec, const TetMesh& mesh, const Eigen::MatrixXd& controls);

// eight markers spread over a body (its extreme surface nodes forward, back, left and
// right, at a third and four fifths of its height): a layout to start from
std::vector<MarkerSpec> spread_markers(const TetMesh& mesh);

}  // namespace sinew
