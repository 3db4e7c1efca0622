// [SECTION] index
//   lifetime: construction (which robot opens), exit
//   frame: background polling, shortcuts, panels and their commands, file dialog
//   answers, the unsaved-changes and recovery questions, the playback clock,
//   autosave; each frame ends with the self test's step and the probe's state
// The actions (files, optimization, exports) are in ui/editor_actions.cpp, the
// probe's state in ui/editor_probe.cpp, the self test in ui/editor_self_test.cpp.
#include "ui/editor.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <imgui.h>

#include "common/atomic_file.hpp"
#include "motors/motor_session.hpp"
#include "ui/viewport.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

namespace {

// the shipped robots, found from the executable (build/app/sinew -> robots/) or the source tree
std::string shipped_robot(const std::string& name) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> roots;
  if (!ec)
    for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) roots.push_back(p);
#ifdef SINEW_SOURCE_DIR
  roots.push_back(SINEW_SOURCE_DIR);
#endif
  for (const auto& r : roots)
    if (fs::is_regular_file(r / "robots" / (name + ".json"), ec)) return (r / "robots" / (name + ".json")).string();
  return "";
}

}  // namespace

// ---------------------------------------------------------------- lifetime

Editor::Editor(EditorOptions options)
    : options_(std::move(options)),
      settings_(options_.config_dir),
      autosave_(settings_.autosave_dir()),
      probe_(options_.probe_path) {
  if (options_.probe_path.empty())
    if (const char* p = std::getenv("SINEW_UI_PROBE")) probe_ = Probe(p);
  // a design left unsaved by a crash comes first: offer it back
  offer_recovery_ = autosave_.exists();
  if (offer_recovery_) recovery_original_ = autosave_.original_path();
  std::string path = options_.robot_path;
  if (path.empty()) {
    std::error_code ec;
    const std::string last = settings_.last_project();
    path = !last.empty() && fs::is_regular_file(last, ec) ? last : shipped_robot("puppy");
  }
  if (!path.empty()) open_robot(path);
  if (doc_.mesh() == nullptr && options_.robot_path.empty()) doc_ = Document::blank("untitled");
}

Editor::~Editor() = default;

bool Editor::init_gl() {
  if (!renderer_.init()) return false;
  frame_robot();
  return true;
}

double Editor::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
}

double Editor::seconds_until_next_frame() const {
  if (options_.self_test || !keys_.empty() || !screenshot_path_.empty()) return 0;
  double wait = 0.5;  // a heartbeat: nothing here should go stale for long
  // workers report progress, and the optimization publishes snapshots
  if (optimization_.busy() || calibration_.busy() || meshing_.busy() || compiler_.task.busy() || motors_.session) wait = 0.1;
  const Playback& p = state_.playback;
  if (p.playing) {
    if (const OptimizationSnapshot* s = optimization_.shown(); s && p.speed > 0)
      wait = std::min(wait, std::max(0.0, (s->model->time_step - p.accum) / p.speed));
  }
  wait = std::min(wait, autosave_.seconds_until_due(doc_, now()));
  // a design being recompiled or a result to pick up: look again soon
  if (doc_.mesh() && !compiler_.up_to_date(doc_)) wait = 0;
  return wait;
}

void Editor::request_quit() {
  after_unsaved_changes([this] { quit_confirmed_ = true; });
}

void Editor::on_exit() {
  motors_.session.reset();  // stops every motor and closes the line
  optimization_.job.cancel_and_wait();
  if (const auto s = optimization_.job.snapshot())
    for (size_t i = 1; i < s->iterations.size(); ++i) frame_stats_.iteration_seconds.push_back(s->iterations[i].seconds);
  // a clean exit leaves no autosave behind (the user chose to keep or discard)
  if (!doc_.dirty()) autosave_.remove();
  if (!options_.frame_stats_path.empty()) (void)write_file_atomic(options_.frame_stats_path, frame_stats_.to_json());
}

// ---------------------------------------------------------------- frame

void Editor::poll_background() {
  optimization_.poll(log_);
  calibration_.poll(log_);
  // the marker names against the tracking file's, again after every edit
  if (tracking_.data && tracking_checked_revision_ != doc_.revision()) {
    tracking_.check(doc_.spec());
    tracking_checked_revision_ = doc_.revision();
  }
  if (auto r = meshing_.import_task.poll()) {
    if (!*r) {
      log_.add("import failed: " + r->error().message, true);
    } else {
      meshing_.take_import(std::move(**r));
      const SurfaceReport& report = meshing_.imported_report;
      const Eigen::Vector3d size = report.bbox_max - report.bbox_min;
      log_.add("imported " + meshing_.imported_path + std::string(": ") + std::to_string(report.vertices) +
               " vertices, " + std::to_string(report.triangles) + " triangles, scaled by " +
               std::to_string(meshing_.placement.scale) + " to " + length_text(size.x()) + " x " +
               length_text(size.y()) + " x " + length_text(size.z()) +
               (report.closed ? "" : " (not closed: see the Body panel)"));
      settings_.add_recent(meshing_.imported_path);
      state_.panels.body = true;
      frame_robot();
    }
  }
  if (auto r = meshing_.mesh_task.poll()) {
    if (!*r) {
      log_.add("tetrahedralization failed: " + r->error().message, true);
    } else {
      auto body = make_body_mesh(std::move((**r).tets), meshing_.imported, false, meshing_.source_id);
      meshing_.last_report = (**r).report;
      meshing_.last_placement = (**r).placement;
      const int nodes = static_cast<int>(body->tets.nodes.rows());
      char cost[96];
      std::snprintf(cost, sizeof cost, "; about %.1f s a rollout", estimated_rollout_seconds(nodes, 168));
      log_.add(std::string("meshed: ") + std::to_string(nodes) + std::string(" nodes, ") +
               std::to_string(body->tets.tets.rows()) + " tets (" + meshing_.last_report.summary() + ")" + cost + "; " +
               body->quality.summary() + "; " + meshing_.last_placement.summary());
      // the same surface again (maybe rescaled): the cables and motor nodes move with the body
      const auto& old = doc_.mesh();
      const bool rebind = old && ((old->source_id != 0 && old->source_id == meshing_.source_id) ||
                                  (meshing_.adopted_from && meshing_.adopted_from == old.get()));
      doc_.set_mesh(body, "Tetrahedralize", rebind);
      meshing_.meshed_source_id = meshing_.source_id;
      meshing_.meshed_placement = meshing_.placement;
      meshing_.adopted_from = nullptr;
      frame_robot();
    }
  }
  if (auto r = meshing_.repair_task.poll()) {
    if (!*r) {
      log_.add("repair failed: " + r->error().message, true);
    } else {
      std::string summary;  // one line for the log
      for (char c : (**r).report.summary()) summary += c == '\n' ? std::string("; ") : std::string(1, c);
      if (summary.size() >= 2) summary.resize(summary.size() - 2);
      meshing_.take_repair(std::move(**r));
      log_.add("repaired: " + summary);
    }
  }
  // an opened robot's own surface is the source for meshing it again (or at another scale)
  if (doc_.mesh() && !meshing_.raw && !meshing_.busy()) meshing_.adopt_body(*doc_.mesh());
  compiler_.poll(doc_);
  if (stand_.poll(doc_, log_)) {
    // the settling is the motion shown, until an optimization's replaces it
    optimization_.show_settling(stand_.settling);
    state_.playback.frame = 0;
    state_.playback.playing = true;
  }
  if (stand_.apply_requested) stand_.apply(doc_, log_);
}

void Editor::handle_shortcuts() {
  const bool typing = ImGui::GetIO().WantTextInput;
  if (keys_.pressed(Key::kEscape)) motors_.stop();  // always, whatever has the focus
  if (keys_.pressed(Key::kF12)) {                     // screenshots work in dialogs too
    const std::string dir = options_.screenshot_dir.empty() ? "." : options_.screenshot_dir;
    char name[64];
    std::snprintf(name, sizeof name, "/sinew_%03d.png", ++screenshots_);
    screenshot_path_ = dir + name;
  }
  if (typing || dialog_.is_open()) return;
  using K = Command::Kind;
  if (keys_.pressed(Key::kZ, true)) run({keys_.pressed_with_shift(Key::kZ) ? K::kRedo : K::kUndo, ""});
  if (keys_.pressed(Key::kY, true)) run({K::kRedo, ""});
  if (keys_.pressed(Key::kS, true)) run({keys_.pressed_with_shift(Key::kS) ? K::kSaveAs : K::kSave, ""});
  if (keys_.pressed(Key::kO, true))
    dialog_.open(FileDialog::Mode::kOpen, FilePurpose::kOpenRobot, "Open robot", {".json"},
                 fs::path(doc_.path()).parent_path().string());
  if (keys_.pressed(Key::kN, true)) run({K::kNew, ""});
  if (keys_.pressed(Key::kQ, true)) run({K::kQuit, ""});
  Tool& tool = state_.tool;
  if (keys_.pressed(Key::kF)) frame_robot();
  if (keys_.pressed(Key::kSpace)) state_.playback.playing = !state_.playback.playing;
  if (keys_.pressed(Key::kEscape)) {
    tool = Tool::kNavigate;
    state_.playback.playing = false;
  }
  if (keys_.pressed(Key::kN)) tool = Tool::kNavigate;
  if (keys_.pressed(Key::kC)) tool = Tool::kRouteCable;
  if (keys_.pressed(Key::kP)) tool = Tool::kDrawPath;
  if (keys_.pressed(Key::kB)) tool = Tool::kSelectNodes;
  if (keys_.pressed(Key::kM)) tool = Tool::kPlaceMarker, state_.panels.markers = true;
  if (keys_.pressed(Key::kF5)) run({keys_.pressed_with_shift(Key::kF5) ? K::kCancelOptimization : K::kStartOptimization, ""});
  // Delete removes the selected cable point
  Selection& sel = state_.selection;
  const auto& cables = doc_.spec().cables;
  if ((keys_.pressed(Key::kDelete) || keys_.pressed(Key::kBackspace)) && sel.cable >= 0 &&
      sel.cable < static_cast<int>(cables.size()) && sel.point >= 0 &&
      sel.point < static_cast<int>(cables[sel.cable].points.size())) {
    const int c = sel.cable, p = sel.point;
    doc_.edit("Delete cable point", [&](RobotSpec& s) { s.cables[c].points.erase(s.cables[c].points.begin() + p); }, 0);
    sel.point = -1;
  } else if ((keys_.pressed(Key::kDelete) || keys_.pressed(Key::kBackspace)) && tool == Tool::kPlaceMarker &&
             sel.marker >= 0 && sel.marker < static_cast<int>(doc_.spec().markers.size())) {
    // with the marker tool, Delete removes the selected marker
    const int i = sel.marker;
    doc_.edit("Delete marker", [&](RobotSpec& s) { s.markers.erase(s.markers.begin() + i); }, 0);
    sel.marker = -1;
  }
}

void Editor::draw_panels(Commands& commands) {
  EditorState& s = state_;
  PanelVisibility& open = s.panels;
  const OptimizationSnapshot* shown = optimization_.shown();
  const bool busy = optimization_.busy();
  ShowMenuBar({doc_, settings_, s.selection, shown, busy}, s.tool, open, dialog_, probe_, commands);
  begin_column(s.column);  // the left column: Body, Material, Cables, Motors (widgets.hpp)
  if (open.body) ShowBodyPanel(&open.body, s.column, doc_, meshing_, stand_, s.view, dialog_, probe_, log_);
  if (open.material) ShowMaterialPanel(&open.material, s.column, doc_, s.tool, compiler_.model.get());
  if (open.cables) ShowCablesPanel(&open.cables, s.column, doc_, s.selection, s.tool, probe_, log_);
  if (open.motors) ShowMotorsPanel(&open.motors, s.column, doc_, s.selection, probe_);
  if (open.path) ShowPathPanel(&open.path, doc_, s.selection, s.tool, probe_, log_);
  if (open.gait) ShowGaitPanel(&open.gait, doc_, s.selection, probe_, log_);
  if (open.optimize)
    ShowOptimizePanel(&open.optimize, doc_, s.selection, *optimization_.snapshot, optimization_.verdict_result(), busy,
                      &open.gait, &optimization_.optimize_cables, optimization_.design_pending(doc_), probe_, commands);
  if (open.playback)
    ShowPlaybackPanel(&open.playback, doc_, s.selection, shown, optimization_.shows_settling(), s.playback, s.view, dialog_,
                      probe_, log_, tracking_);
  if (open.markers) ShowMarkersPanel(&open.markers, doc_, s.selection, s.tool, tracking_, probe_);
  // motors and calibration play a run's controls, never the settling's
  const OptimizationSnapshot* run = optimization_.shown_run();
  if (open.calibrate) ShowCalibratePanel(&open.calibrate, doc_, calibration_, tracking_, run, dialog_, probe_, log_);
  if (open.hardware) ShowHardwarePanel(&open.hardware, doc_, run, s.playback.frame, motors_, probe_, log_);
  if (open.fields) ShowAllFieldsPanel(&open.fields, doc_, s.field_filter, probe_);
  if (open.log) ShowLogPanel(&open.log, log_);
  if (open.help) ShowHelpWindow(&open.help);
  if (sweep_.open) ShowSweepPanel(sweep_, dialog_, probe_, commands);
  ShowStatusBar(s.tool, log_, *optimization_.snapshot, busy, doc_, compiler_.problem, &open.log);
}

void Editor::run(const Command& c) {
  using K = Command::Kind;
  switch (c.kind) {
    case K::kNew: new_design(); break;
    case K::kOpenRobot: on_drop({c.path}); break;  // a recent file may be a robot, a result or a mesh
    case K::kSave: save(false); break;
    case K::kSaveAs: save(true); break;
    case K::kQuit: request_quit(); break;
    case K::kUndo: doc_.undo(); break;
    case K::kRedo: doc_.redo(); break;
    case K::kFrameRobot: frame_robot(); break;
    case K::kStartOptimization: start_optimization(false); break;
    case K::kContinueOptimization: start_optimization(true); break;
    case K::kCancelOptimization: optimization_.job.cancel(); break;
    case K::kAcceptDesign: optimization_.accept_design(doc_, log_); break;
    case K::kDiscardDesign: optimization_.discard_design(doc_, log_); break;
    case K::kOpenSweepTask: open_robot(c.path, fs::path(c.path).parent_path().string() + "/result.json"); break;
  }
}

void Editor::on_file_chosen(FilePurpose purpose, const std::string& p) {
  switch (purpose) {
    case FilePurpose::kOpenRobot: open_robot(p); break;
    case FilePurpose::kOpenResult: open_result(p); break;
    case FilePurpose::kSaveRobot: save_to(p); break;
    case FilePurpose::kImportMesh: meshing_.start_import(p, log_); break;
    case FilePurpose::kExportVtu: export_vtu(p); break;
    case FilePurpose::kExportCsv: export_csv(p); break;
    case FilePurpose::kScreenshot: screenshot_path_ = p; break;
    case FilePurpose::kSaveResult: save_shown_result(p); break;
    case FilePurpose::kOpenSweep: sweep_.load(p); break;
    case FilePurpose::kOpenTracking:
      if (tracking_.open(p, doc_.spec(), log_)) {
        tracking_checked_revision_ = doc_.revision();
        state_.panels.calibrate = true;
      }
      break;
    case FilePurpose::kOpenControls: calibration_.settings.controls_path = p; break;
  }
}

void Editor::draw_lifetime_modals() {
  if (offer_recovery_) {
    const RecoveryChoice choice = ShowRecoveryModal(recovery_original_, probe_);
    if (choice == RecoveryChoice::kRecover) {
      const std::string original = recovery_original_;
      auto d = Document::open_draft(autosave_.dir() + "/robot.json");
      if (!d) {
        log_.add("the autosave could not be read (" + d.error().message + "); it is kept in " + autosave_.dir(), true);
      } else {
        doc_ = std::move(*d);
        forget_previous_design();
        doc_.mark_unsaved_as(original);  // recovered work is unsaved work
        log_.add("recovered the unsaved design; save it to keep it");
        frame_robot();
      }
    } else if (choice == RecoveryChoice::kDiscard) {
      autosave_.remove();
    }
    if (choice != RecoveryChoice::kUndecided) offer_recovery_ = false;
  }
  if (after_unsaved_) {
    const UnsavedChoice choice = ShowUnsavedModal(doc_.spec().name, [this] { return save(false); }, probe_);
    if (choice == UnsavedChoice::kDiscard) {
      autosave_.remove();
      doc_.mark_clean_as(doc_.path());
    }
    if (choice == UnsavedChoice::kSave || choice == UnsavedChoice::kDiscard) {
      auto then = std::move(after_unsaved_);
      after_unsaved_ = nullptr;
      then();
    } else if (choice == UnsavedChoice::kCancel) {
      after_unsaved_ = nullptr;
    }
  }
}

void Editor::frame(int fb_w, int fb_h) {
  (void)fb_w;
  (void)fb_h;
  poll_background();
  // key presses come from the window's callback (a tap shorter than a frame still counts)
  handle_shortcuts();

  Commands commands;
  draw_panels(commands);
  for (const Command& c : commands) run(c);
  draw_lifetime_modals();
  if (dialog_.draw(probe_, settings_.recent())) on_file_chosen(dialog_.purpose(), dialog_.path());
  handle_viewport_input(camera_, doc_, state_, compiler_.model.get(),
                        world_transform(doc_, state_.selection, optimization_.shown()), probe_, log_);
  {
    const OptimizationSnapshot* shown_now = optimization_.shown();
    const SurfaceMesh* imported = pending_surface();
    draw_marker_labels(camera_, world_transform(doc_, state_.selection, shown_now),
                       {doc_, state_, compiler_.model.get(), shown_now, imported, nullptr, tracking_.data.get()});
  }

  // the playback clock advances in simulated time
  if (const OptimizationSnapshot* s = optimization_.shown())
    state_.playback.advance(ImGui::GetIO().DeltaTime, s->model->time_step, static_cast<int>(s->best->states.size()));
  else
    state_.playback.frame = 0;

  keys_.clear();
  if (!offer_recovery_) autosave_.tick(doc_, now(), log_);
  if (options_.self_test) run_self_test_step();
  if (probe_.enabled()) write_probe_state();
}

}  // namespace sinew::ui
