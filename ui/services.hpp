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

// a surface being imported, and meshed into the design's body
struct Meshing {
  BackgroundTask<SurfaceMesh> import_task;
  BackgroundTask<TetMesh> mesh_task;
  std::optional<SurfaceMesh> imported;  // imported, not yet meshed
  SurfaceReport imported_report;        // of `imported`, with its open and non-manifold edges
  std::string imported_path;
  ImportOptions import_options;
  TetrahedralizeOptions tet_options;

  void start_import(const std::string& path, Log& log);
  void start_tetrahedralize(Log& log);
  bool busy() const { return import_task.busy() || mesh_task.busy(); }
};

// the design compiled (off the UI thread, once it stops changing): for checks and motor nodes
struct DesignCompiler {
  BackgroundTask<std::shared_ptr<const Model>> task;
  std::uint64_t compiled_revision = 0, compiling_revision = 0;
  std::shared_ptr<const Model> model;  // the current design compiled, if it compiles
  std::string problem;                 // why it does not compile, "" if it does
  // picks up a finished compile and starts the next one when the design changed
  void poll(const Document& doc);
  bool up_to_date(const Document& doc) const { return compiled_revision == doc.revision(); }
};

// the optimization job and the motion it shows
struct Optimization {
  OptimizationJob job;
  std::shared_ptr<const OptimizationSnapshot> snapshot = job.snapshot();  // latest from job
  bool shown_is_loaded = false;  // the motion is a result opened from a file (simulated by job)

  void poll() { snapshot = job.snapshot(); }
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
