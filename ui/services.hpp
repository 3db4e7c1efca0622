#pragma once
// The editor's services: work that runs beside the UI (importing and meshing a
// surface, compiling the design, the optimization job), the motors, and the log.
// Each takes copies of the design and hands back values or immutable snapshots
// (STYLE.md 10); panels get the services they use, never the Editor.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calib/calibrate.hpp"
#include "calib/tracking.hpp"
#include "job/calibration_job.hpp"
#include "job/optimization_job.hpp"
#include "mesh/mesh_io.hpp"
#include "model/model.hpp"
#include "ui/background_task.hpp"
#include "ui/document.hpp"

namespace sinew {
class MotorSession;
}

namespace sinew::ui {

// the log panel's lines and the status bar's last message
class Log {
 public:
  void add(const std::string& message, bool error = false);
  void clear() { lines_.clear(); }
  const std::deque<std::pair<std::string, bool>>& lines() const { return lines_; }  // message, is error
  const std::string& status() const { return status_; }
  bool status_is_error() const { return status_error_; }

 private:
  std::deque<std::pair<std::string, bool>> lines_;
  std::string status_;
  bool status_error_ = false;
};

// how an imported surface becomes metres: the file's unit, a factor, or fitted to a length
struct ImportScale {
  enum class Mode { kUnits, kFactor, kFitLength };
  Mode mode = Mode::kFitLength;
  double unit = 1.0;         // kUnits: metres per file unit (1, 0.01, 0.001, 0.0254)
  double factor = 1.0;       // kFactor: metres per file unit, any value
  double fit_length = 0.13;  // kFitLength: the longest horizontal extent [m] (the shipped robots' size)
  // metres per file unit for `raw` (a surface in file units)
  double metres_per_unit(const SurfaceMesh& raw) const;
};

// a tet mesh and how it was made (the node budget's report)
struct MeshedBody {
  TetMesh tets;
  TetrahedralizeReport report;
};

// the surface the body is meshed from, and meshing it: an imported file, or the body's
// own boundary (so an opened robot can be re-meshed or rescaled); it stays after meshing
struct Meshing {
  BackgroundTask<SurfaceMesh> import_task;
  BackgroundTask<MeshedBody> mesh_task;
  std::optional<SurfaceMesh> raw;       // as read, turned upright, in file units
  SurfaceReport raw_report;             // of `raw`, with its open and non-manifold edges
  ImportScale scale;                    // of this source
  ImportScale import_scale;             // the choice for imported files (an adopted body is at factor 1)
  SurfacePlacement placement;           // raw -> imported: the scale, and onto the ground
  std::optional<SurfaceMesh> imported;  // raw placed: what is shown and meshed [m]
  SurfaceReport imported_report;        // of `imported`
  std::string imported_path;            // the file, or "" for the body's own surface
  std::uint64_t source_id = 0;          // which surface this is (a new import is a new source)
  const BodyMesh* adopted_from = nullptr;  // the body whose surface this is (identity only, never read)
  std::uint64_t meshed_source_id = 0;   // the source of the body meshed last
  SurfacePlacement meshed_placement;    // and its placement (what the body is now)
  UpAxis up_axis = UpAxis::kY;
  TetrahedralizeOptions tet_options = default_tet_options();
  TetrahedralizeReport last_report;

  static TetrahedralizeOptions default_tet_options();
  void start_import(const std::string& path, Log& log);
  // takes a finished import: the scale is applied at once (fit to length by default)
  void take_import(SurfaceMesh surface);
  // the design's body surface as the source (an opened robot), at its own size
  void adopt_body(const BodyMesh& body);
  // recomputes `imported` from `raw` after the scale changed
  void apply_scale();
  // true when the body was meshed from this source at this scale (nothing to apply)
  bool scale_applied() const;
  void start_tetrahedralize(Log& log);
  bool busy() const { return import_task.busy() || mesh_task.busy(); }
  void clear();  // a new or opened design: nothing of the previous one's surface
};

// what a rollout of `steps` steps costs on a body of `nodes` nodes, estimated from
// BENCHMARKS.md (2 cores: 15.7 ms a step at 626 nodes, about nodes^1.5) [s]
double estimated_rollout_seconds(int nodes, int steps);

// the design compiled (off the UI thread, once it stops changing): for checks and motor nodes
struct DesignCompiler {
  BackgroundTask<std::shared_ptr<const Model>> task;
  std::uint64_t compiled_revision = 0, compiling_revision = 0;
  std::shared_ptr<const Model> model;  // the current design compiled, if it compiles
  std::string problem;                 // why it does not compile, "" if it does
  // picks up a finished compile and starts the next one when the design changed
  void poll(const Document& doc);
  bool up_to_date(const Document& doc) const { return compiled_revision == doc.revision(); }
  // a new or opened design: nothing compiled yet (a compile of the previous one is dropped)
  void reset();
};

// the optimization job and the motion it shows
struct Optimization {
  OptimizationJob job;
  std::shared_ptr<const OptimizationSnapshot> snapshot = job.snapshot();  // latest from job
  bool shown_is_loaded = false;  // the motion is a result opened from a file (simulated by job)
  std::uint64_t forgotten_sequence = 0;  // snapshots up to this one belong to a design no longer open
  std::uint64_t logged_sequence = 0;     // the last snapshot whose failure was logged

  // picks up the latest snapshot; a failure goes to the log in full, once
  void poll(Log& log);
  // a new or opened design: stops the run and shows nothing of it any more
  void forget();
  bool busy() const { return job.busy(); }
  // the motion the playback panel shows, if any
  const OptimizationSnapshot* shown() const {
    return snapshot && snapshot->best && snapshot->model ? snapshot.get() : nullptr;
  }
  // starts optimizing `gait` of the design (from the shown result with warm_start); false if not started
  bool start(const Document& doc, const GaitSettings& gait, bool warm_start, Log& log);
  // simulates a result file's controls on the design; false if not started
  bool open_result(const std::string& path, const Document& doc, Log& log);
};

// ---------------------------------------------------------------- tracking and calibration

// a tracking file opened beside the design (File > Open tracking): what a camera saw of the
// real robot, drawn beside the simulated markers during playback
struct Tracking {
  std::shared_ptr<const TrackingData> data;
  std::string path;
  // in words: the robot's markers the file lacks and the file's markers the robot lacks ("" if they match)
  std::string mismatch;
  // reads the file; a bad file is logged with its line and column and nothing changes
  bool open(const std::string& file, const RobotSpec& spec, Log& log);
  void check(const RobotSpec& spec);  // the names again (markers added, renamed, deleted)
  void clear();
};
// the mismatch between the robot's marker names and the tracking file's, in words ("" if none)
std::string marker_mismatch(const RobotSpec& spec, const TrackingData& tracking);
// marker `column` of the tracking at time t [s]: linear between the two frames around t, if both
// saw it (an occluded marker is missing, never zero); none outside the tracked time
std::optional<Eigen::Vector3d> tracked_position(const TrackingData& tracking, int column, double t);

// the simulated markers of a motion at step k against the tracking at time k * time_step
struct MarkerComparison {
  std::vector<Eigen::Vector3d> simulated;               // per model marker
  std::vector<std::optional<Eigen::Vector3d>> tracked;  // per model marker, if the tracking has it then
  double rms_m = 0;                                     // over the markers compared
  int compared = 0;
};
MarkerComparison compare_markers(const Model& model, const Eigen::VectorXd& x, int step, const TrackingData* tracking);

// what the Calibrate panel asks for
struct CalibrationSettings {
  std::vector<ModelParameter> fit = {ModelParameter::kYoungsModulus, ModelParameter::kFriction};
  bool controls_from_file = false;  // else the shown motion's controls (the current result)
  std::string controls_path;        // a result file (its zero-slack u_post, as `play` sends) or a controls file
  bool align_rigid = false;
  double time_offset = 0;           // [s]
  int max_iterations = 10;
};

// the calibration job and what it shows; the design changes only on apply
struct Calibration {
  CalibrationJob job;
  std::shared_ptr<const CalibrationSnapshot> snapshot = job.snapshot();
  CalibrationSettings settings;
  std::uint64_t forgotten_sequence = 0;  // snapshots up to this one belong to a design no longer open
  std::uint64_t logged_sequence = 0;     // the last snapshot whose failure was logged
  std::uint64_t applied_sequence = 0;    // the snapshot whose fit was applied to the design
  std::uint64_t applied_revision = 0;    // the design's revision right after applying it

  void poll(Log& log);
  void forget();
  bool busy() const { return job.busy(); }
  // the controls to fit against: the shown motion's, or the settings' file; an error in words
  Result<Eigen::MatrixXd> played_controls(const Document& doc, const OptimizationSnapshot* shown) const;
  // starts fitting; false (and logged) if it cannot start
  bool start(const Document& doc, const OptimizationSnapshot* shown, const Tracking& tracking, Log& log);
  // a finished fit for this very design (the revision it started from), not applied yet
  bool can_apply(const Document& doc) const;
  // writes the fitted values into the design as one undo step; earlier results become stale
  // (they were computed for the design before); false (and logged) if it cannot
  bool apply(Document& doc, Log& log);
};

// the motors: a session made for the design's wiring on Connect
struct Motors {
  Motors();
  ~Motors();
  std::unique_ptr<MotorSession> session;
  std::uint64_t revision = 0;  // of the design the session was made for
  std::string port;
  int baud = 115200, cycles = 2;
  bool dry_run = false;
  void stop();  // every motor, now
};

}  // namespace sinew::ui
