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
