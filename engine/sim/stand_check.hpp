#pragma once
// The stand check: does a design stand on the ground under its own weight, and if not,
// what happens (it squashes, tips, falls or slides) and what change makes it stand. The
// robot settles from rest with zero controls while its tilt, sag and centre of mass are
// watched; the verdict is read from what the body did, not from a load estimate, and every
// advised change is tried (the design re-settled with it) before it is advised.
// `sinew --headless check`, the editor's Body panel and the settling of simulate and
// optimize all use it.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/json_archive.hpp"
#include "model/model.hpp"
#include "sim/rollout.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {

enum class Stance {
  kStands,     // comes to rest upright, over its feet
  kSquashes,   // comes down on its feet: its centre of mass sinks by much of its height
  kTips,       // turns over part way (onto other feet, a knee, its side) and rests tilted
  kFalls,      // turns over by more than 45 degrees: lies on its side, back or face
  kSlides,     // stays upright but its centre of mass travels over the ground
  kUnsettled,  // the solver stopped before it came to rest
};
const char* stance_word(Stance s);  // "stands", "squashes", "tips", "falls", "slides", "does not settle"

// a foot in the settled state
struct StandFoot {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // [m]
  double area = 0;                                     // contact area, projected on the ground [m^2]
  int nodes = 0;
};

// one cable at rest against its motor's range
struct CableStandCheck {
  std::string name;
  std::string motor;              // "" when no motor drives it
  double rest_length = 0;         // [m] along its points on the rest shape
  double settled_length = 0;      // [m] in the settled state
  double assembly_length = 0;     // alpha0 [m]
  double max_contraction = 0;     // [m] of its motor (0 without one)
  double slack = 0;               // [m] the motor takes in before this cable pulls (0: taut)
  bool range_fits = true;         // the motor pulls in at most three quarters of the cable's length
};

// a change to the robot file: the field's path as the file writes it, and its new value
struct StandAdvice {
  std::string field;              // "material.youngs_modulus", "motor_mass.mass", ...
  Json value;
  std::string why;                // one sentence for a designer
};

struct StandReport {
  Stance verdict = Stance::kStands;
  bool advice_verified = false;   // the advised changes were tried and the robot then stood
  std::string stance_after_advice;  // what the last tried change did ("stands", or why it did not help)
  int advice_rounds = 0;          // re-settlings with advice tried (1: the first change proposed made it stand)
  // the body
  double total_mass = 0, body_mass = 0, motor_mass = 0;  // [kg]
  double youngs_modulus = 0;      // [Pa]
  double com_height_rest = 0;     // [m] above its lowest point, on the rest shape
  double com_height = 0;          // [m] above the ground, settled
  double sag = 0;                 // [m] how far the centre of mass came down
  double tilt_deg = 0;            // settled, from upright
  double max_tilt_deg = 0;        // the largest tilt while settling
  Eigen::Vector2d com_travel = Eigen::Vector2d::Zero();  // (x, z) [m] of the centre of mass while settling
  // support: the feet of the rest shape, and the centre of mass over them
  int rest_feet = 0;
  double rest_support_margin = 0; // [m] > 0: the rest COM's projection inside the feet's hull by this much
  std::vector<StandFoot> feet;    // in the settled state, largest first
  double contact_area = 0;        // [m^2] the settled feet together
  double pressure = 0;            // [Pa] the weight over contact_area
  double strain = 0;              // sag / com_height_rest
  double support_margin = 0;      // [m] the settled COM against the settled feet's hull
  // how it went
  int steps = 0;
  double max_speed = 0;           // [m/s] at the end
  StepStatus status = StepStatus::kConverged;
  double seconds_per_step = 0;    // measured while settling [s]
  int rollout_steps = 0;          // the robot file's default rollout
  double rollout_seconds = 0;     // the expected cost of one rollout of rollout_steps [s]
  std::vector<CableStandCheck> cables;
  std::vector<StandAdvice> advice;
  std::string description;        // the verdict in one sentence with its numbers
  // the settling of the design as given, frame by frame (the rest shape first, then each
  // step's state), with StandCheckOptions::keep_frames; not written by to_json
  std::vector<Eigen::VectorXd> frames;
  std::string summary() const;    // the report for a terminal, several lines
  Json to_json() const;
};

struct StandCheckOptions {
  int max_steps = 400;            // settling steps
  double velocity_tolerance = 1e-4;  // [m/s]: at rest below it
  bool advise = true;             // work out (and try) the changes that make it stand
  int advice_rounds = 3;          // re-settlings while looking for a change that works
  const std::atomic<bool>* cancel = nullptr;
  bool keep_frames = false;       // fill StandReport::frames (the editor plays the settling)
};

// settles the compiled design and says what it did; with options.advise, the advised
// changes of a design that does not stand are applied to `spec`, re-compiled on `mesh` and
// re-settled, up to advice_rounds times, so the advice is what made it stand (or the report
// says it did not find one). Errors: the spec does not compile, or cancelled.
Result<StandReport> check_stand(const RobotSpec& spec, const TetMesh& mesh, const StandCheckOptions& options = {});

// the verdict of a state the robot settled to (no advice): simulate and optimize use it to
// refuse a design that did not stand and say why
StandReport classify_settling(const Model& model, const SettleResult& settled, const std::vector<double>& tilt_history = {});

// simulate and optimize refuse a settling that squashed, fell over or did not settle; a
// body that tipped onto a tilted rest or crept still gets its motion
bool stood_enough(const StandReport& report);
// why settling failed, for a designer: what the body did, with its numbers, and where to
// get a change that makes it stand
std::string settle_failure_message(const Model& model, const SettleResult& result);

// the spec with the advice applied (each field set by its path); an advice that names no
// field of the file is an error
Result<RobotSpec> apply_stand_advice(const RobotSpec& spec, const std::vector<StandAdvice>& advice);

}  // namespace sinew
