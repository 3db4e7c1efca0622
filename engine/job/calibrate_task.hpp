#pragma once
// Calibrating a robot is calibrate() (calib/calibrate.hpp), with its options, progress and
// cancel flag; the command line (app/cmd_calibrate.cpp), a sweep's worker
// (sweep/task_runner.cpp) and the editor's job (job/calibration_job.hpp) all call it. What
// the two file-driven callers share besides is reading its inputs, here, and the progress
// line.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "calib/calibrate.hpp"
#include "calib/tracking.hpp"
#include "common/result.hpp"
#include "io/trajectory_io.hpp"
#include "mesh/mesh.hpp"
#include "model/model.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

struct CalibrationInputs {
  TetMesh mesh;
  std::shared_ptr<const Model> model;
  TrackingData tracking;
  ControlSequence controls_file;
  Eigen::MatrixXd controls;  // K by #motors: what was played
  bool used_post = false;    // the controls are a result's zero-slack u_post
};

// the body mesh, the compiled robot, the tracking file and the controls that were played:
// a result file's zero-slack controls (what `play` sends) unless `use_u`
Result<CalibrationInputs> load_calibration_inputs(const RobotSpec& spec, const std::string& tracking_path,
                                                  const std::string& controls_path, bool use_u = false);

// "iteration 3: rms marker error 0.850 mm  youngs_modulus 30010  (4.2 s)"
std::string calibration_progress_text(const CalibrationIteration& it, const std::vector<ModelParameter>& fit);

}  // namespace sinew
