#pragma once
// The editor's state and its frame: menus, panels, the viewport and its tools.
// Panels live in ui/panels/*.cpp (one file each) as members of Editor, so each
// reads like a page of the user's workflow; this header is the map.
//
// Threads: the UI thread owns everything here. Slow work runs in
// BackgroundTasks (import, meshing, compiling) and the OptimizationJob, which
// take copies of the design and hand back values or immutable snapshots.
#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "job/optimization_job.hpp"
#include "mesh/mesh_io.hpp"
#include "model/model.hpp"
#include "ui/background_task.hpp"
#include "ui/camera.hpp"
#include "ui/document.hpp"
#include "ui/file_dialog.hpp"
#include "ui/probe.hpp"
#include "ui/renderer.hpp"
#include "ui/settings.hpp"

namespace sinew {
class MotorSession;
}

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

enum class Tool { kNavigate, kRouteCable, kDrawPath, kSelectNodes };
const char* to_string(Tool tool);

enum class BodyColoring { kPlain, kStrain };

// Where a frame's time goes [s]: building the ImGui frame (panels, input), building
// and submitting the viewport's scene, submitting ImGui's draw data, and swapping
// (which waits for the rasterizer: with Mesa's llvmpipe, the fill).
struct FramePhases {
  double ui = 0, scene = 0, imgui_gl = 0, swap = 0;
};

// Frame times [s], split by whether an optimization was running: the time to make a
// frame (input to presented), with its phases, and the interval from one frame's start
// to the next for frames drawn back to back (while the user interacts).
struct FrameStats {
  struct Series {
    std::vector<double> frame, interval;
    std::vector<FramePhases> phases;
  };
  Series idle, optimizing;
  std::vector<double> iteration_seconds;  // the optimizer's iterations that ran meanwhile (its own timing)
  // interval < 0: the frame followed a wait, not another frame
  void add(double frame_seconds, double interval, const FramePhases& phases, bool busy) {
    Series& s = busy ? optimizing : idle;
    s.frame.push_back(frame_seconds);
    s.phases.push_back(phases);
    if (interval >= 0) s.interval.push_back(interval);
  }
  std::string to_json() const;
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
  void on_key(int key, int mods) { keys_.emplace_back(key, mods); }
  // called after the frame was drawn: screenshots need the finished frame
  void after_render(int framebuffer_width, int framebuffer_height);
  void record_frame_time(double frame_seconds, double interval, const FramePhases& phases) {
    frame_stats_.add(frame_seconds, interval, phases, job_.busy());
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
  // [SECTION] panels (ui/panels/*.cpp)
  void draw_menu_bar();
  void draw_body_panel();
  void draw_material_panel();
  void draw_cables_panel();
  void draw_motors_panel();
  void draw_path_panel();
  void draw_gait_panel();
  void draw_optimize_panel();
  void draw_playback_panel();
  void draw_hardware_panel();
  void stop_motors();
  void draw_log_panel();
  void draw_status_bar();
  void draw_recovery_modal();
  void draw_unsaved_modal();
  void draw_help_window();

  // [SECTION] viewport (ui/viewport.cpp)
  void handle_viewport_input(int width, int height);
  void build_scene(DrawList& list);
  bool pick_surface(double px, double py, CablePoint& out, Eigen::Vector3d& world) const;
  bool pick_ground(double px, double py, Eigen::Vector3d& world) const;
  Eigen::Matrix4d world_transform() const;  // the incline shown as a tilted ground
  void frame_robot();

  // [SECTION] actions (ui/editor.cpp, ui/actions.cpp)
  void new_design();
  void open_robot(const std::string& path);
  void open_result(const std::string& path);
  bool save(bool ask_path);
  void save_to(const std::string& path);
  void import_surface_file(const std::string& path);
  void start_tetrahedralize();
  void start_optimization(bool warm_start);
  void export_vtu(const std::string& dir);
  void export_csv(const std::string& path);
  void request_screenshot(const std::string& path);
  void log(const std::string& message, bool error = false);
  void poll_background();
  void autosave_tick();
  void run_self_test_step();
  std::string selected_gait_name();
  GaitSettings selected_gait();
  const OptimizationSnapshot* shown_result() const;  // the motion the playback panel shows

  EditorOptions options_;
  Settings settings_;
  Document doc_;
  Camera camera_;
  Renderer renderer_;
  DrawList scene_;
  Probe probe_;
  FileDialog dialog_;

  // background work
  OptimizationJob job_;
  std::shared_ptr<const OptimizationSnapshot> snapshot_;  // latest from job_
  BackgroundTask<SurfaceMesh> import_task_;
  BackgroundTask<TetMesh> mesh_task_;
  BackgroundTask<std::shared_ptr<const Model>> compile_task_;
  std::uint64_t compiled_revision_ = 0, compiling_revision_ = 0;
  std::shared_ptr<const Model> design_model_;  // the current design compiled (for checks, motor nodes)
  std::string design_problem_;                 // why the design does not compile, "" if it does
  std::optional<SurfaceMesh> imported_;        // imported, not yet meshed
  SurfaceReport imported_report_;
  ImportOptions import_options_;
  std::string imported_path_;
  TetrahedralizeOptions tet_options_;

  // tools and selection
  std::string gait_name_ = "walk";  // the gait the path, gait and optimize panels work on
  Tool tool_ = Tool::kNavigate;
  int selected_cable_ = -1, selected_point_ = -1, selected_motor_ = -1;
  int dragging_point_ = -1;
  bool box_selecting_ = false;
  Eigen::Vector2d box_start_{0, 0}, box_end_{0, 0};
  bool show_tets_ = false, show_cut_ = false, show_contact_ = false;
  double cut_height_ = 0.5;  // fraction of the body's z extent shown in cut-away
  BodyColoring coloring_ = BodyColoring::kStrain;
  bool color_cables_by_tension_ = true;

  // the motors (ui/panels/hardware_panel.cpp): a session made for the design's wiring on Connect
  std::unique_ptr<MotorSession> motors_;
  std::uint64_t motors_revision_ = 0;
  std::string motor_port_;
  int motor_baud_ = 115200, motor_cycles_ = 2;
  bool motor_dry_run_ = false;

  // playback
  int frame_ = 0;
  bool playing_ = false;
  double play_speed_ = 1.0, play_accum_ = 0.0;
  bool loop_ = true;
  std::shared_ptr<const OptimizationSnapshot> loaded_;  // a result opened from a file (simulated by job_)
  bool shown_is_loaded_ = false;

  // panels shown (the View menu); their order is the self-test's
  struct PanelFlag {
    const char* name;
    bool* open;
  };
  std::vector<PanelFlag> panels();
  bool show_body_ = true, show_material_ = true, show_cables_ = true, show_motors_ = true, show_path_ = true,
       show_gait_ = false, show_optimize_ = true, show_playback_ = true, show_hardware_ = false, show_log_ = false,
       show_help_ = false;

  // files and lifetime
  std::deque<std::pair<std::string, bool>> log_;  // message, is error
  std::string status_;
  bool status_error_ = false;
  double last_autosave_ = 0;
  std::uint64_t autosaved_revision_ = 0;
  bool offer_recovery_ = false;
  bool quit_requested_ = false, quit_confirmed_ = false;
  enum class AfterUnsaved { kNothing, kQuit, kNew, kOpen } after_unsaved_ = AfterUnsaved::kNothing;
  std::string pending_open_;
  std::string screenshot_path_;
  int screenshots_ = 0;
  FrameStats frame_stats_;
  std::vector<std::pair<int, int>> keys_;  // GLFW key presses (key, modifiers) since the last frame
  std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();
  double now() const;

  // self test
  int self_test_step_ = 0, self_test_failures_ = 0;
  bool self_test_done_ = false;
};

}  // namespace sinew::ui
