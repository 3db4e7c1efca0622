#pragma once
// Control sequences, what drives the motors, shared by the command line and the editor:
//  - JSON {"dt": s, "mode": "contraction"|"tension" (optional), "motors": [{"name": .., "u": [..]}, ..]}
//    (a motor of an optimization result also has "u_post": [..], the zero-slack controls),
//    also found under the key "controls" of a larger object (an optimization result, whose
//    other keys are its own); read strictly through the JSON archive (common/json_archive.hpp)
//  - CSV
//      step,<motor name>,<motor name>,...
//      1,0.0,0.001
// Every error message names the file, the place in it, and what to try.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/field.hpp"
#include "common/result.hpp"
#include "model/model.hpp"
#include "spec/gait_spec.hpp"

namespace sinew {

struct ControlSequence {
  std::optional<double> dt;                   // [s] the steps were made for; CSV files carry none
  ControlMode mode = ControlMode::kContraction;
  std::vector<std::string> motors;            // motor names, in file order
  std::vector<std::vector<double>> values;    // values[m][k-1]: motor m at step k
  // an optimization result's zero-slack controls "u_post", like values; empty where the file has none
  std::vector<std::vector<double>> values_post;
  int length() const;                         // the longest sequence (steps the file describes)
};

// ---------------------------------------------------------------- the JSON file's fields

// one motor's entry in "motors"
struct MotorControls {
  std::string name;
  std::vector<double> u;                      // one value per step
  std::optional<std::vector<double>> u_post;  // an optimization result's zero-slack controls, one per step
  bool operator==(const MotorControls&) const = default;
};

// the controls object: the whole file, or "controls" of a result file
struct ControlsFile {
  double dt = 0;
  ControlMode mode = ControlMode::kContraction;
  std::vector<MotorControls> motors;
  bool operator==(const ControlsFile&) const = default;
};

template <class V, FieldsOf<MotorControls> T>
void visit_fields(V& v, T& m) {
  v(Field("name").named("Motor").about("the motor's name in the robot file").required().nonempty(), m.name);
  v(Field("u").named("Controls").about("one value per step: a contraction [m] or a tension [N], as mode says").required(), m.u);
  v(Field("u_post").named("Zero-slack controls").about("the optimizer's controls with the slack taken up, one per step"), m.u_post);
}

template <class V, FieldsOf<ControlsFile> T>
void visit_fields(V& v, T& c) {
  // only the lower bound: match_controls compares dt with the robot's time step and says which to change
  v(Field("dt").named("Time step").in("s").about("the time step the controls were made for").required()
        .gt(0, "the time step the controls were made for"), c.dt);
  v(Field("mode").named("Control mode").about("contraction: u is the cable's contraction [m]; tension: its tension [N]"), c.mode);
  v(Field("motors").named("Motors").required(), c.motors);
}

// the file's content and the sequence, both ways (a sequence without dt has dt 0 in the file)
ControlSequence control_sequence_of(const ControlsFile& file);
ControlsFile controls_file_of(const ControlSequence& controls);

// ---------------------------------------------------------------- reading and writing

// `source` names the text in error messages (usually the file path)
Result<ControlSequence> parse_controls_json(const std::string& text, const std::string& source = "controls");
Result<ControlSequence> parse_controls_csv(const std::string& text, const std::string& source = "controls");
// reads a file; ".csv" files are CSV, everything else JSON
Result<ControlSequence> load_controls(const std::string& path);

// the K by #motors control matrix (row k-1 drives step k) for a robot whose motors
// are named `motor_names` and which steps with `time_step`: motors are matched by
// name, every robot motor needs values and every file motor must exist, the file's dt
// must equal the time step, and sequences shorter than `steps` hold their last value
Result<Eigen::MatrixXd> match_controls(const ControlSequence& controls, const std::vector<std::string>& motor_names,
                                       double time_step, int steps, const std::string& source = "controls");
Result<Eigen::MatrixXd> match_controls(const ControlSequence& controls, const Model& model, int steps,
                                       const std::string& source = "controls");

// the inverse: a sequence from a control matrix, for writing with controls_to_json
ControlSequence make_control_sequence(const Model& model, const Eigen::MatrixXd& controls,
                                      ControlMode mode = ControlMode::kContraction);
std::string controls_to_json(const ControlSequence& controls);

}  // namespace sinew
