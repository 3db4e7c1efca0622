// [SECTION] index
//   lifetime: construction (which robot opens), recovery, exit
//   frame: background polling, panels, shortcuts, playback clock, autosave, self test
//   actions: files, import and meshing, optimization, exports
#include "ui/editor.hpp"
#include "ui/widgets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"
#include "io/trajectory_io.hpp"
#include "model/compile.hpp"
#include "motors/motor_session.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

const char* to_string(Tool tool) {
  switch (tool) {
    case Tool::kNavigate: return "navigate";
    case Tool::kRouteCable: return "route-cable";
    case Tool::kDrawPath: return "draw-path";
    case Tool::kSelectNodes: return "select-nodes";
  }
  return "?";
}

std::string FrameStats::to_json() const {
  auto percentiles = [](std::vector<double> v, nlohmann::json& j) {
    j["frames"] = v.size();
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    auto pct = [&](double p) { return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))] * 1e3; };
    j["p50_ms"] = pct(0.5);
    j["p99_ms"] = pct(0.99);
    j["max_ms"] = v.back() * 1e3;
  };
  auto summary = [&](const Series& s) {
    nlohmann::json j;
    percentiles(s.frame, j["frame"]);
    percentiles(s.interval, j["interval"]);
    const std::pair<const char*, double FramePhases::*> fields[] = {
        {"ui", &FramePhases::ui}, {"scene", &FramePhases::scene}, {"imgui_gl", &FramePhases::imgui_gl}, {"swap", &FramePhases::swap}};
    for (const auto& [name, field] : fields) {
      std::vector<double> p;
      for (const auto& f : s.phases) p.push_back(f.*field);
      percentiles(p, j["phases"][name]);
      j["phases"][name].erase("frames");
    }
    return j;
  };
  nlohmann::json j;
  j["idle"] = summary(idle);
  j["optimizing"] = summary(optimizing);
  j["optimizer_iteration_seconds"] = iteration_seconds;
  return j.dump(2);
}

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
    : options_(std::move(options)), settings_(options_.config_dir), probe_(options_.probe_path) {
  if (options_.probe_path.empty())
    if (const char* p = std::getenv("SINEW_UI_PROBE")) probe_ = Probe(p);
  // a design left unsaved by a crash comes first: offer it back
  std::error_code ec;
  offer_recovery_ = fs::is_regular_file(settings_.autosave_dir() + "/robot.json", ec);
  std::string path = options_.robot_path;
  if (path.empty()) {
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
  if (job_.busy() || import_task_.busy() || mesh_task_.busy() || compile_task_.busy() || motors_) wait = 0.1;
  if (playing_) {
    if (const OptimizationSnapshot* s = shown_result(); s && s->model && play_speed_ > 0)
      wait = std::min(wait, std::max(0.0, (s->model->time_step - play_accum_) / play_speed_));
  }
  if (doc_.dirty() && doc_.revision() != autosaved_revision_) wait = std::min(wait, std::max(0.0, last_autosave_ + 5.0 - now()));
  // a design being recompiled or a result to pick up: look again soon
  if (doc_.mesh() && compiled_revision_ != doc_.revision()) wait = 0;
  return wait;
}

void Editor::request_quit() {
  if (doc_.dirty()) {
    after_unsaved_ = AfterUnsaved::kQuit;
    quit_requested_ = true;
  } else {
    quit_confirmed_ = true;
  }
}

void Editor::on_exit() {
  motors_.reset();  // stops every motor and closes the line
  job_.cancel_and_wait();
  if (const auto s = job_.snapshot())
    for (size_t i = 1; i < s->iterations.size(); ++i) frame_stats_.iteration_seconds.push_back(s->iterations[i].seconds);
  // a clean exit leaves no autosave behind (the user chose to keep or discard)
  std::error_code ec;
  if (!doc_.dirty()) fs::remove_all(settings_.autosave_dir(), ec);
  if (!options_.frame_stats_path.empty()) (void)write_file_atomic(options_.frame_stats_path, frame_stats_.to_json());
}

void Editor::log(const std::string& message, bool error) {
  status_ = message;
  status_error_ = error;
  log_.emplace_back(message, error);
  if (log_.size() > 500) log_.pop_front();
  if (error) std::fprintf(stderr, "sinew: %s\n", message.c_str());
}

std::vector<Editor::PanelFlag> Editor::panels() {
  return {{"Body", &show_body_},         {"Material", &show_material_}, {"Cables", &show_cables_},
          {"Motors", &show_motors_},     {"Target path", &show_path_},  {"Gait", &show_gait_},
          {"Optimize", &show_optimize_}, {"Playback", &show_playback_}, {"Motor hardware", &show_hardware_},
          {"Log", &show_log_},           {"Help", &show_help_}};
}

// ---------------------------------------------------------------- frame

void Editor::poll_background() {
  snapshot_ = job_.snapshot();
  if (auto r = import_task_.poll()) {
    if (!*r) {
      log("import failed: " + r->error().message, true);
    } else {
      imported_ = std::move(**r);
      imported_report_ = analyze_surface(*imported_);
      log("imported " + imported_path_ + std::string(": ") + std::to_string(imported_report_.vertices) + " vertices, " +
          std::to_string(imported_report_.triangles) + " triangles" +
          (imported_report_.closed ? "" : " (not closed: see the Body panel)"));
      show_body_ = true;
      frame_robot();
    }
  }
  if (auto r = mesh_task_.poll()) {
    if (!*r) {
      log("tetrahedralization failed: " + r->error().message, true);
    } else {
      auto body = make_body_mesh(std::move(**r), imported_, false);
      log(std::string("meshed: ") + std::to_string(body->tets.nodes.rows()) + std::string(" nodes, ") + std::to_string(body->tets.tets.rows()) +
          " tets; " + body->quality.summary());
      doc_.set_mesh(body, "Tetrahedralize");
      imported_.reset();
      frame_robot();
    }
  }
  if (auto r = compile_task_.poll()) {
    compiled_revision_ = compiling_revision_;
    if (*r) {
      design_model_ = **r;
      design_problem_.clear();
    } else {
      design_model_.reset();
      design_problem_ = r->error().message;
    }
  }
  // recompile the design (off the UI thread) a moment after it stops changing
  if (doc_.mesh() && compiled_revision_ != doc_.revision() && compiling_revision_ != doc_.revision() &&
      !compile_task_.busy()) {
    compiling_revision_ = doc_.revision();
    RobotSpec spec = doc_.spec();
    auto mesh = doc_.mesh();
    compile_task_.start("compiling the design", [spec, mesh](const std::atomic<bool>&) -> Result<std::shared_ptr<const Model>> {
      return compile_model(spec, mesh->tets);
    });
  }
}

void Editor::frame(int fb_w, int fb_h) {
  ImGuiIO& io = ImGui::GetIO();
  poll_background();

  // shortcuts (shown in the menus)
  const bool typing = io.WantTextInput;
  // key presses come from the window's callback (a tap shorter than a frame still counts)
  auto pressed = [&](int key, bool ctrl) {
    for (const auto& e : keys_)
      if (e.first == key && ((e.second & GLFW_MOD_CONTROL) != 0) == ctrl) return true;
    return false;
  };
  auto shift_pressed = [&](int key) {
    for (const auto& e : keys_)
      if (e.first == key && (e.second & GLFW_MOD_SHIFT)) return true;
    return false;
  };
  if (pressed(GLFW_KEY_ESCAPE, false)) stop_motors();  // always, whatever has the focus
  if (pressed(GLFW_KEY_F12, false)) {  // screenshots work in dialogs too
    const std::string dir = options_.screenshot_dir.empty() ? "." : options_.screenshot_dir;
    char name[64];
    std::snprintf(name, sizeof name, "/sinew_%03d.png", ++screenshots_);
    request_screenshot(dir + name);
  }
  if (!typing && !dialog_.is_open()) {
    if (pressed(GLFW_KEY_Z, true)) shift_pressed(GLFW_KEY_Z) ? doc_.redo() : doc_.undo();
    if (pressed(GLFW_KEY_Y, true)) doc_.redo();
    if (pressed(GLFW_KEY_S, true)) save(shift_pressed(GLFW_KEY_S));
    if (pressed(GLFW_KEY_O, true))
      dialog_.open(FileDialog::Mode::kOpen, "open", "Open robot", {".json"}, fs::path(doc_.path()).parent_path().string());
    if (pressed(GLFW_KEY_N, true)) new_design();
    if (pressed(GLFW_KEY_Q, true)) request_quit();
    {
      if (pressed(GLFW_KEY_F, false)) frame_robot();
      if (pressed(GLFW_KEY_SPACE, false)) playing_ = !playing_;
      if (pressed(GLFW_KEY_ESCAPE, false)) {
        tool_ = Tool::kNavigate;
        playing_ = false;
      }
      if (pressed(GLFW_KEY_N, false)) tool_ = Tool::kNavigate;
      if (pressed(GLFW_KEY_C, false)) tool_ = Tool::kRouteCable;
      if (pressed(GLFW_KEY_P, false)) tool_ = Tool::kDrawPath;
      if (pressed(GLFW_KEY_B, false)) tool_ = Tool::kSelectNodes;
      if (pressed(GLFW_KEY_F5, false)) shift_pressed(GLFW_KEY_F5) ? job_.cancel() : start_optimization(false);
      if ((pressed(GLFW_KEY_DELETE, false) || pressed(GLFW_KEY_BACKSPACE, false)) &&
          selected_cable_ >= 0 && selected_cable_ < static_cast<int>(doc_.spec().cables.size()) && selected_point_ >= 0 &&
          selected_point_ < static_cast<int>(doc_.spec().cables[selected_cable_].points.size())) {
        const int c = selected_cable_, p = selected_point_;
        doc_.edit("Delete cable point", [&](RobotSpec& s) { s.cables[c].points.erase(s.cables[c].points.begin() + p); }, 0);
        selected_point_ = -1;
      }
    }
  }

  draw_menu_bar();
  if (show_body_) draw_body_panel();
  if (show_material_) draw_material_panel();
  if (show_cables_) draw_cables_panel();
  if (show_motors_) draw_motors_panel();
  if (show_path_) draw_path_panel();
  if (show_gait_) draw_gait_panel();
  if (show_optimize_) draw_optimize_panel();
  if (show_playback_) draw_playback_panel();
  if (show_hardware_) draw_hardware_panel();
  if (show_log_) draw_log_panel();
  if (show_help_) draw_help_window();
  draw_status_bar();
  draw_recovery_modal();
  draw_unsaved_modal();
  if (dialog_.draw(probe_, settings_.recent())) {
    const std::string p = dialog_.path(), what = dialog_.purpose();
    if (what == "open") open_robot(p);
    else if (what == "open-result") open_result(p);
    else if (what == "save") save_to(p);
    else if (what == "import") import_surface_file(p);
    else if (what == "export-vtu") export_vtu(p);
    else if (what == "export-csv") export_csv(p);
    else if (what == "screenshot") request_screenshot(p);
    else if (what == "save-result" && shown_result() && shown_result()->result) {
      if (auto st = save_result(p, *shown_result()->result); !st) log(st.error().message, true);
      else log("saved result " + p);
    }
  }
  handle_viewport_input(fb_w, fb_h);

  // the playback clock advances in simulated time
  if (const OptimizationSnapshot* s = shown_result(); s && s->best && s->model) {
    const int frames = static_cast<int>(s->best->states.size());
    if (playing_ && frames > 1) {
      play_accum_ += io.DeltaTime * play_speed_;
      const double dt = s->model->time_step;
      while (play_accum_ >= dt) {
        play_accum_ -= dt;
        if (++frame_ >= frames) {
          frame_ = loop_ ? 0 : frames - 1;
          if (!loop_) playing_ = false;
        }
      }
    }
    frame_ = std::clamp(frame_, 0, frames - 1);
  } else {
    frame_ = 0;
  }

  keys_.clear();
  autosave_tick();
  if (options_.self_test) run_self_test_step();

  // what a GUI test needs to know
  if (probe_.enabled()) {
    auto& st = probe_.state();
    st["revision"] = doc_.revision();
    st["dirty"] = doc_.dirty();
    st["path"] = doc_.path();
    st["tool"] = to_string(tool_);
    st["cables"] = doc_.spec().cables.size();
    st["selected_cable"] = selected_cable_;
    st["selected_cable_points"] = selected_cable_ >= 0 && selected_cable_ < static_cast<int>(doc_.spec().cables.size())
                                      ? static_cast<int>(doc_.spec().cables[selected_cable_].points.size())
                                      : 0;
    st["motors"] = doc_.spec().motors.size();
    st["has_result"] = shown_result() && shown_result()->result;
    st["screenshots"] = screenshots_;
    st["job"] = to_string(snapshot_->state);
    st["job_message"] = snapshot_->message;
    st["iterations"] = snapshot_->iterations.empty() ? 0 : static_cast<int>(snapshot_->iterations.size()) - 1;
    st["status"] = status_;
    st["status_error"] = status_error_;
    st["frame"] = frame_;
    st["recovery_offered"] = offer_recovery_;
    st["dialog_open"] = dialog_.is_open();
    st["design_problem"] = design_problem_;
    st["meshing"] = mesh_task_.busy() || import_task_.busy();
    st["has_mesh"] = doc_.mesh() != nullptr;
    const auto g = selected_gait();
    st["gait"] = g.name;
    st["target_points"] = g.target.kind == TargetPath::Kind::kPolyline ? g.target.polyline.size() : 0;  // start included
    probe_.flush(now());
  }
}

// ---------------------------------------------------------------- autosave and recovery

void Editor::autosave_tick() {
  if (!doc_.dirty() || doc_.revision() == autosaved_revision_ || now() - last_autosave_ < 5.0 || offer_recovery_) return;
  last_autosave_ = now();
  autosaved_revision_ = doc_.revision();
  const std::string dir = settings_.autosave_dir();
  std::error_code ec;
  fs::create_directories(dir, ec);
  RobotSpec s = doc_.spec();
  if (doc_.mesh()) {
    if (auto st = write_medit(dir + "/robot.mesh", doc_.mesh()->tets); !st) {
      log("autosave failed: " + st.error().message, true);
      return;
    }
    s.body.tet_mesh_path = "robot.mesh";
    s.body.surface_mesh_path.clear();
  }
  nlohmann::json meta;
  meta["original_path"] = doc_.path();
  meta["revision"] = doc_.revision();
  if (auto st = write_file_atomic(dir + "/robot.json", robot_to_json(s)); !st) {
    log("autosave failed: " + st.error().message, true);
    return;
  }
  (void)write_file_atomic(dir + "/meta.json", meta.dump(2));
}

void Editor::draw_recovery_modal() {
  if (!offer_recovery_) return;
  ImGui::OpenPopup("Recover unsaved design?");
  if (ImGui::BeginPopupModal("Recover unsaved design?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    const std::string dir = settings_.autosave_dir();
    std::string original;
    {
      std::ifstream in(dir + "/meta.json");
      std::stringstream ss;
      ss << in.rdbuf();
      auto j = nlohmann::json::parse(ss.str(), nullptr, false);
      if (j.is_object() && j.contains("original_path") && j["original_path"].is_string()) original = j["original_path"];
    }
    ImGui::Text("Sinew did not close cleanly last time, and a design had unsaved changes.");
    ImGui::Text("Design: %s", original.empty() ? "(never saved)" : original.c_str());
    if (tipped(ImGui::Button("Recover it", ImVec2(140, 0)), "open the autosaved design (it stays unsaved until you save it)")) {
      auto d = Document::open_draft(dir + "/robot.json");
      if (!d) {
        log("the autosave could not be read (" + d.error().message + "); it is kept in " + dir, true);
      } else {
        doc_ = std::move(*d);
        doc_.mark_clean_as(original);
        doc_.edit("Recover", [](RobotSpec&) {});  // recovered work is unsaved work
        log("recovered the unsaved design; save it to keep it");
        frame_robot();
      }
      offer_recovery_ = false;
      ImGui::CloseCurrentPopup();
    }
    probe_.item("recovery.recover");
    ImGui::SameLine();
    if (tipped(ImGui::Button("Discard it", ImVec2(140, 0)), "delete the autosaved design and open as usual")) {
      std::error_code ec;
      fs::remove_all(dir, ec);
      offer_recovery_ = false;
      ImGui::CloseCurrentPopup();
    }
    probe_.item("recovery.discard");
    ImGui::EndPopup();
  }
}

void Editor::draw_unsaved_modal() {
  if (!quit_requested_) return;
  ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes.", doc_.spec().name.c_str());
    auto proceed = [&] {
      quit_requested_ = false;
      ImGui::CloseCurrentPopup();
      switch (after_unsaved_) {
        case AfterUnsaved::kQuit: quit_confirmed_ = true; break;
        case AfterUnsaved::kNew: doc_ = Document::blank("untitled"); break;
        case AfterUnsaved::kOpen: {
          auto d = Document::open(pending_open_);
          if (d) {
            doc_ = std::move(*d);
            settings_.add_recent(pending_open_);
            frame_robot();
          }
          break;
        }
        case AfterUnsaved::kNothing: break;
      }
      after_unsaved_ = AfterUnsaved::kNothing;
    };
    if (tipped(ImGui::Button("Save", ImVec2(110, 0)), "save the design, then go on")) {
      if (save(false)) proceed();
    }
    probe_.item("unsaved.save");
    ImGui::SameLine();
    if (tipped(ImGui::Button("Don't save", ImVec2(110, 0)), "go on and lose the unsaved changes")) {
      std::error_code ec;
      fs::remove_all(settings_.autosave_dir(), ec);
      doc_.mark_clean_as(doc_.path());
      proceed();
    }
    probe_.item("unsaved.discard");
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(110, 0))) {
      quit_requested_ = false;
      after_unsaved_ = AfterUnsaved::kNothing;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

// ---------------------------------------------------------------- self test

// opens and closes every panel and menu, a few frames each; any GL error fails it
void Editor::run_self_test_step() {
  auto all = panels();
  const int per_panel = 4;
  const int n = static_cast<int>(all.size());
  const int step = self_test_step_++;
  if (step == 0)
    for (auto& p : all) *p.open = false;
  const int panel = step / per_panel, phase = step % per_panel;
  if (panel < n) {
    *all[panel].open = phase < 2;  // two frames open, two closed
    if (phase == 0) std::printf("self-test: panel %s\n", all[panel].name);
  } else if (panel == n) {
    for (auto& p : all) *p.open = true;  // everything at once
    tool_ = static_cast<Tool>(phase % 4);
  } else if (panel == n + 1) {
    for (auto& p : all) *p.open = false;
  } else {
    self_test_done_ = true;
  }
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    std::printf("self-test: GL error 0x%x at step %d\n", e, step);
    ++self_test_failures_;
  }
}

// ---------------------------------------------------------------- actions

void Editor::new_design() {
  if (doc_.dirty()) {
    after_unsaved_ = AfterUnsaved::kNew;
    quit_requested_ = true;
    return;
  }
  doc_ = Document::blank("untitled");
  selected_cable_ = selected_point_ = selected_motor_ = -1;
  log("new design: import a body mesh (File > Import mesh) to start");
}

void Editor::open_robot(const std::string& path) {
  if (doc_.dirty()) {
    pending_open_ = path;
    after_unsaved_ = AfterUnsaved::kOpen;
    quit_requested_ = true;
    return;
  }
  auto d = Document::open(path);
  if (!d) {
    log("could not open " + path + ": " + d.error().message, true);
    return;
  }
  doc_ = std::move(*d);
  selected_cable_ = selected_point_ = selected_motor_ = -1;
  settings_.add_recent(path);
  log("opened " + path);
  frame_robot();
}

bool Editor::save(bool ask_path) {
  if (ask_path || doc_.path().empty()) {
    dialog_.open(FileDialog::Mode::kSave, "save", "Save robot as", {".json"},
                 doc_.path().empty() ? "" : fs::path(doc_.path()).parent_path().string(),
                 doc_.path().empty() ? doc_.spec().name + ".json" : fs::path(doc_.path()).filename().string());
    return false;
  }
  save_to(doc_.path());
  return !doc_.dirty();
}

void Editor::save_to(const std::string& path) {
  if (auto st = doc_.save(path); !st) {
    log("not saved: " + st.error().message + " (your design is unchanged in the editor; try another folder)", true);
    return;
  }
  std::error_code ec;
  fs::remove_all(settings_.autosave_dir(), ec);
  settings_.add_recent(path);
  log("saved " + path);
}

void Editor::import_surface_file(const std::string& path) {
  imported_path_ = path;
  const ImportOptions opts = import_options_;
  import_task_.start("importing " + path, [path, opts](const std::atomic<bool>& cancel) {
    ImportOptions o = opts;
    o.cancel = &cancel;
    return import_surface(path, o);
  });
  log("importing " + path + " ...");
}

void Editor::start_tetrahedralize() {
  if (!imported_) return;
  SurfaceMesh surface = *imported_;
  const TetrahedralizeOptions opts = tet_options_;
  mesh_task_.start("tetrahedralizing", [surface, opts](const std::atomic<bool>& cancel) -> Result<TetMesh> {
    TetrahedralizeOptions o = opts;
    o.cancel = &cancel;  // TetGen runs in a child process: cancel kills it at once
    return tetrahedralize(surface, o);
  });
  log("tetrahedralizing ...");
}

std::string Editor::selected_gait_name() {
  const auto& gaits = doc_.gaits();
  if (gaits.empty() || gaits.count(gait_name_)) return gait_name_;
  return gaits.count("walk") ? "walk" : gaits.begin()->first;
}

GaitSettings Editor::selected_gait() {
  const auto& gaits = doc_.gaits();
  const std::string name = selected_gait_name();
  if (auto it = gaits.find(name); it != gaits.end()) return it->second;
  GaitSettings g;
  g.name = name;
  return g;
}

void Editor::start_optimization(bool warm_start) {
  if (job_.busy()) {
    log("an optimization is already running: cancel it first", true);
    return;
  }
  if (!doc_.mesh()) {
    log("the design has no body yet: import and tetrahedralize a mesh first", true);
    return;
  }
  OptimizationRequest req;
  req.spec = doc_.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc_.mesh(), &doc_.mesh()->tets);
  req.gait = selected_gait();
  req.design_revision = doc_.revision();
  req.source = {doc_.path(), robot_to_json(doc_.spec())};
  // the editor's frames come first: at +10 the optimizer yields the cores while a frame
  // is made (p99 29 ms against 35 ms at +5, Puppy, two cores, bench/editor_frame_time.sh)
  // and takes them back between frames, which the editor draws only when needed
  req.nice_increment = 10;
  if (warm_start) {
    const OptimizationSnapshot* s = shown_result();
    if (!s || !s->result) {
      log("no result to continue from: start an optimization first", true);
      return;
    }
    if (s->design_revision != doc_.revision()) {
      log("the result was computed for an earlier version of the design: start a new optimization", true);
      return;
    }
    req.warm_keyframes = s->result->keyframes;
  }
  shown_is_loaded_ = false;
  if (auto st = job_.start(std::move(req)); !st) {
    log(st.error().message, true);
    return;
  }
  frame_ = 0;
  playing_ = true;
  log(std::string(warm_start ? "continuing" : "started") + " optimizing gait '" + selected_gait_name() + "'");
}

void Editor::open_result(const std::string& path) {
  auto rec = load_result(path);
  if (!rec) {
    log("could not open result: " + rec.error().message, true);
    return;
  }
  if (!doc_.mesh()) {
    log("open the robot the result was computed for first (" + rec->robot_path + ")", true);
    return;
  }
  if (static_cast<int>(rec->motor_names.size()) != static_cast<int>(doc_.spec().motors.size())) {
    log(std::string("the result drives ") + std::to_string(rec->motor_names.size()) + " motors, this design has " +
            std::to_string(doc_.spec().motors.size()) + ": open the robot it was computed for (" + rec->robot_path + ")",
        true);
    return;
  }
  if (!rec->gait) {
    log("the result's gait settings cannot be read: empty", true);
    return;
  }
  if (job_.busy()) job_.cancel_and_wait();
  OptimizationRequest req;
  req.spec = doc_.spec();
  req.mesh = std::shared_ptr<const TetMesh>(doc_.mesh(), &doc_.mesh()->tets);
  req.gait = *rec->gait;
  req.gait.iterations = 0;  // simulate it, do not optimize
  req.warm_keyframes = rec->keyframes;
  req.design_revision = doc_.revision();
  req.source = {doc_.path(), robot_to_json(doc_.spec())};
  if (auto st = job_.start(std::move(req)); !st) {
    log(st.error().message, true);
    return;
  }
  shown_is_loaded_ = true;
  frame_ = 0;
  playing_ = true;
  log("simulating result " + path);
}

const OptimizationSnapshot* Editor::shown_result() const {
  return snapshot_ && snapshot_->best && snapshot_->model ? snapshot_.get() : nullptr;
}

void Editor::export_vtu(const std::string& dir) {
  const OptimizationSnapshot* s = shown_result();
  if (!s) {
    log("no motion to export: optimize or open a result first", true);
    return;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (auto st = write_vtu_animation(dir, s->model->mesh, s->best->states, s->model->time_step); !st)
    log("export failed: " + st.error().message, true);
  else
    log(std::string("wrote ") + std::to_string(s->best->states.size()) + " frames to " + dir + "/motion.pvd (open it in ParaView)");
}

void Editor::export_csv(const std::string& path) {
  const OptimizationSnapshot* s = shown_result();
  if (!s || !s->result) {
    log("no finished result to export: let the optimization finish, or cancel it to keep its best", true);
    return;
  }
  if (auto st = write_file_atomic(path, result_controls_csv(*s->result)); !st)
    log("export failed: " + st.error().message, true);
  else
    log("wrote motor trajectories to " + path);
}

void Editor::request_screenshot(const std::string& path) { screenshot_path_ = path; }

void Editor::on_drop(const std::vector<std::string>& paths) {
  for (const auto& p : paths) {
    std::string ext = fs::path(p).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".json") {
      // a result file names its format; anything else is a robot
      std::ifstream in(p);
      std::string head(256, '\0');
      in.read(head.data(), static_cast<std::streamsize>(head.size()));
      if (head.find("sinew-result") != std::string::npos) open_result(p);
      else open_robot(p);
    } else {
      import_surface_file(p);
    }
    return;  // one file at a time
  }
}

}  // namespace sinew::ui
