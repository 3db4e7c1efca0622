// The editor's actions: files (new, open, save, drop), results, optimization,
// exports, screenshots. Anything that would lose unsaved work asks first.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <GL/gl.h>
#include <stb_image_write.h>

#include "common/atomic_file.hpp"
#include "io/result_io.hpp"
#include "io/vtu_io.hpp"
#include "ui/editor.hpp"
#include "ui/viewport.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

void Editor::after_unsaved_changes(std::function<void()> then) {
  if (doc_.dirty()) after_unsaved_ = std::move(then);
  else then();
}

void Editor::new_design() {
  after_unsaved_changes([this] {
    doc_ = Document::blank("untitled");
    forget_previous_design();
    log_.add("new design: import a body mesh (File > Import mesh) to start");
  });
}

void Editor::open_robot(const std::string& path, const std::string& then_result) {
  after_unsaved_changes([this, path, then_result] {
    auto d = Document::open(path);
    if (!d) {
      log_.add("could not open " + path + ": " + d.error().message, true);
      return;
    }
    doc_ = std::move(*d);
    forget_previous_design();
    settings_.add_recent(path);
    log_.add("opened " + path);
    frame_robot();
    std::error_code ec;
    if (!then_result.empty() && fs::exists(then_result, ec)) {
      open_result(then_result);
      return;
    }
    // the result saved with the design: shown again (simulated, not optimized) if it was
    // computed for the design as the file has it
    const SavedResult& kept = doc_.saved_result();
    if (!kept.problem.empty()) {
      log_.add("the result beside it (" + kept.path + ") cannot be read: " + kept.problem, true);
    } else if (kept.record && !kept.current) {
      log_.add("the result beside it (" + kept.path + ") was computed for an earlier version of the design: not shown "
               "(File > Open result shows it anyway, as computed for another design)", true);
    } else if (kept.record && optimization_.open_record(kept.record, kept.path, doc_, log_)) {
      log_.add("restoring the result saved with the design (" + kept.path + ")");
      state_.playback.frame = 0;
      state_.playback.playing = true;
    }
  });
}

bool Editor::save(bool ask_path) {
  if (ask_path || doc_.path().empty()) {
    dialog_.open(FileDialog::Mode::kSave, FilePurpose::kSaveRobot, "Save robot as", {".json"},
                 doc_.path().empty() ? "" : fs::path(doc_.path()).parent_path().string(),
                 doc_.path().empty() ? doc_.spec().name + ".json" : fs::path(doc_.path()).filename().string());
    return false;
  }
  save_to(doc_.path());
  return !doc_.dirty();
}

void Editor::save_to(const std::string& path) {
  // the latest result computed for this design is kept with it
  const ResultRecord* result = optimization_.result_for(doc_);
  if (auto st = doc_.save(path, result); !st) {
    log_.add("not saved: " + st.error().message + " (your design is unchanged in the editor; try another folder)", true);
    return;
  }
  autosave_.remove();
  settings_.add_recent(path);
  log_.add("saved " + path + (result ? " with its result (" + result_path_beside(path) + ")" : std::string()));
}

void Editor::frame_robot() {
  ui::frame_robot(camera_, doc_, pending_surface());
}

const SurfaceMesh* Editor::pending_surface() const {
  if (!meshing_.imported) return nullptr;
  return !doc_.mesh() || !meshing_.scale_applied() ? &*meshing_.imported : nullptr;
}

void Editor::forget_previous_design() {
  meshing_.clear();
  tracking_.clear();
  calibration_.forget();
  compiler_.reset();
  optimization_.forget();
  state_.selection.clear_design();
  state_.playback.frame = 0;
  state_.playback.playing = false;
  state_.drag = ViewportDrag{};
}

void Editor::start_optimization(bool warm_start) {
  if (!optimization_.start(doc_, selected_gait(doc_, state_.selection), warm_start, log_)) return;
  state_.playback.frame = 0;
  state_.playback.playing = true;
}

void Editor::open_result(const std::string& path) {
  if (!optimization_.open_result(path, doc_, log_)) return;
  state_.playback.frame = 0;
  state_.playback.playing = true;
}

void Editor::save_shown_result(const std::string& path) {
  const OptimizationSnapshot* s = optimization_.shown();
  if (!s || !s->result) return;
  if (auto st = save_result(path, *s->result); !st) log_.add(st.error().message, true);
  else log_.add("saved result " + path);
}

void Editor::export_vtu(const std::string& dir) {
  const OptimizationSnapshot* s = optimization_.shown();
  if (!s) {
    log_.add("no motion to export: optimize or open a result first", true);
    return;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (auto st = write_vtu_animation(dir, s->model->mesh, s->best->states, s->model->time_step); !st)
    log_.add("export failed: " + st.error().message, true);
  else
    log_.add(std::string("wrote ") + std::to_string(s->best->states.size()) + " frames to " + dir +
             "/motion.pvd (open it in ParaView)");
}

void Editor::export_csv(const std::string& path) {
  const OptimizationSnapshot* s = optimization_.shown();
  if (!s || !s->result) {
    log_.add("no finished result to export: let the optimization finish, or cancel it to keep its best", true);
    return;
  }
  if (auto st = write_file_atomic(path, result_controls_csv(*s->result)); !st)
    log_.add("export failed: " + st.error().message, true);
  else
    log_.add("wrote motor trajectories to " + path);
}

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
      meshing_.start_import(p, log_);
    }
    return;  // one file at a time
  }
}

void Editor::render_viewport(int fb_w, int fb_h) {
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const OptimizationSnapshot* shown = optimization_.shown();
  const SurfaceMesh* imported = pending_surface();
  build_scene(scene_, {doc_, state_, compiler_.model.get(), shown, imported, imported ? &meshing_.imported_report : nullptr,
                       tracking_.data.get(), optimization_.candidate_cables(doc_)});
  const Eigen::Matrix4d vp = camera_.projection(double(fb_w) / std::max(fb_h, 1)) * camera_.view();
  renderer_.draw(scene_, vp, world_transform(doc_, state_.selection, shown));
}

void Editor::after_render(int fb_w, int fb_h) {
  if (screenshot_path_.empty()) return;
  std::vector<unsigned char> px(static_cast<size_t>(fb_w) * fb_h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  stbi_flip_vertically_on_write(1);
  if (stbi_write_png(screenshot_path_.c_str(), fb_w, fb_h, 3, px.data(), fb_w * 3))
    log_.add("screenshot " + screenshot_path_);
  else
    log_.add("could not write the screenshot " + screenshot_path_ + " (is the folder writable?)", true);
  screenshot_path_.clear();
}

}  // namespace sinew::ui
