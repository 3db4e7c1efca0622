#pragma once
// The editor: the design (Document), what the user is doing with it
// (EditorState: tool, selection, view, playback, open panels), the services
// that work beside the UI (ui/services.hpp), and the window's frame that ties
// them together. Panels are free functions (ui/panels/panels.hpp) given exactly
// the state and services they use; the editor runs what they ask for.
//
// Threads: the UI thread owns everything here. Slow work runs in
// BackgroundTasks (import, meshing, compiling) and the OptimizationJob, which
// take copies of the design and hand back values or immutable snapshots.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "ui/autosave.hpp"
#include "ui/camera.hpp"
#include "ui/document.hpp"
#include "ui/editor_state.hpp"
#include "ui/file_dialog.hpp"
#include "ui/frame_stats.hpp"
#include "ui/keys.hpp"
#include "ui/panels/panels.hpp"
#include "ui/probe.hpp"
#include "ui/renderer.hpp"
#include "ui/services.hpp"
#include "ui/settings.hpp"

namespace sinew::ui {

struct EditorOptions {
  std::string robot_path;        // open this robot (else the last project, else the Puppy)
  std::string config_dir;        // settings, layout, recent files, autosave ("" = ~/.config/sinew)
  std::string frame_stats_path;  // write frame-time statistics here on exit
  std::string probe_path;        // test automation (probe.hpp); also SINEW_UI_PROBE
  std::string screenshot_dir;    // F12 screenshots go here ("" = the current directory)
  bool self_test = false;        // open and close every panel, check for GL errors, quit
  int width = 1280, height = 800;
  // frames a second at most (0: no cap): what vsync does on a desktop, for displays that
  // do not throttle (Xvfb, some remote desktops), so the editor leaves the optimizer the rest
  double max_fps = 60;
};

class Editor {
 public:
  explicit Editor(EditorOptions options);
  ~Editor();

  // one frame: ImGui (between NewFrame and Render) and the viewport's GL drawing
  void frame(int framebuffer_width, int framebuffer_height);
  void render_viewport(int framebuffer_width, int framebuffer_height);
  bool init_gl();
  bool wants_quit() const { return quit_confirmed_; }
  void request_quit();
  void on_drop(const std::vector<std::string>& paths);
  void on_key(KeyPress key) { keys_.add(key); }
  // called after the frame was drawn: screenshots need the finished frame
  void after_render(int framebuffer_width, int framebuffer_height);
  void record_frame_time(double frame_seconds, double interval, const FramePhases& phases) {
    frame_stats_.add(frame_seconds, interval, phases, optimization_.busy());
  }
  // How long the editor can wait for input before its picture changes by itself (the
  // playback's next step, a worker's progress, an autosave); 0 = draw the next frame now.
  // The window draws on input, and otherwise only when this says so.
  double seconds_until_next_frame() const;
  const FrameStats& frame_stats() const { return frame_stats_; }
  int self_test_result() const { return self_test_failures_; }
  bool self_test_done() const { return self_test_done_; }
  void on_exit();

 private:
  // [SECTION] frame (ui/editor.cpp)
  void poll_background();
  void handle_shortcuts();
  void draw_panels(Commands& commands);
  void run(const Command& command);
  void on_file_chosen(FilePurpose purpose, const std::string& path);
  void draw_lifetime_modals();
  void advance_playback(double real_seconds);
  double now() const;

  // [SECTION] the probe's state (ui/editor_probe.cpp)
  void write_probe_state();

  // [SECTION] self test (ui/editor_self_test.cpp)
  void run_self_test_step();

  // [SECTION] actions (ui/editor_actions.cpp)
  void new_design();
  // then_result: a result file to open once the robot is open (a sweep task's), if it exists
  void open_robot(const std::string& path, const std::string& then_result = "");
  void open_result(const std::string& path);
  bool save(bool ask_path);
  void save_to(const std::string& path);
  void start_optimization(bool warm_start);
  void export_vtu(const std::string& dir);
  void export_csv(const std::string& path);
  void save_shown_result(const std::string& path);
  void frame_robot();
  // the surface being meshed, while it differs from the body (imported, or rescaled): else null
  const SurfaceMesh* pending_surface() const;
  // a new or opened design: the previous one's surface, compiled model, run and selection go
  void forget_previous_design();
  // runs `then` now, or after the user saved or discarded the unsaved changes
  void after_unsaved_changes(std::function<void()> then);

  EditorOptions options_;
  Settings settings_;
  Document doc_;
  EditorState state_;

  // services
  Log log_;
  Meshing meshing_;
  StandCheck stand_;  // the Body panel's "Check stand"
  DesignCompiler compiler_;
  Optimization optimization_;
  Tracking tracking_;        // File > Open tracking: beside the playback, and what Calibrate fits to
  Calibration calibration_;  // the calibration job (Calibrate panel)
  std::uint64_t tracking_checked_revision_ = 0;
  Motors motors_;
  Autosave autosave_;
  SweepView sweep_;  // the sweep panel's folder and table

  // the window
  Camera camera_;
  Renderer renderer_;
  DrawList scene_;
  Probe probe_;
  FileDialog dialog_;
  KeyPresses keys_;
  std::string screenshot_path_;
  int screenshots_ = 0;
  FrameStats frame_stats_;
  std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();

  // lifetime
  bool offer_recovery_ = false;
  std::string recovery_original_;        // where the autosaved design was last saved ("" if never)
  std::function<void()> after_unsaved_;  // waits for the unsaved-changes question while set
  bool quit_confirmed_ = false;

  // self test
  int self_test_step_ = 0, self_test_failures_ = 0;
  bool self_test_done_ = false;
};

}  // namespace sinew::ui
