// Autosave, recovery and the unsaved-changes question (ui/autosave.hpp).
#include "ui/autosave.hpp"

#include <filesystem>

#include <imgui.h>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

namespace {
constexpr double kInterval = 5.0;  // [s] between autosaves

// what the autosave knows about the design it saved; read leniently: a damaged file loses
// only the path the recovery question shows
struct AutosaveMeta {
  std::string original_path;  // where the design was saved last ("" if never)
  double revision = 0;        // the document's edit counter (a double holds it exactly to 2^53)
};
template <class V, FieldsOf<AutosaveMeta> T>
void visit_fields(V& v, T& m) {
  v(Field("original_path"), m.original_path);
  v(Field("revision").ge(0), m.revision);
}
}  // namespace

bool Autosave::exists() const {
  std::error_code ec;
  return fs::is_regular_file(dir_ + "/robot.json", ec);
}

void Autosave::remove() const {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

double Autosave::seconds_until_due(const Document& doc, double now) const {
  if (!doc.dirty() || doc.revision() == revision_) return 1e9;
  return std::max(0.0, last_ + kInterval - now);
}

void Autosave::tick(const Document& doc, double now, Log& log) {
  if (!doc.dirty() || doc.revision() == revision_ || now - last_ < kInterval) return;
  last_ = now;
  revision_ = doc.revision();
  std::error_code ec;
  fs::create_directories(dir_, ec);
  RobotSpec s = doc.spec();
  if (doc.mesh()) {
    if (auto st = write_medit(dir_ + "/robot.mesh", doc.mesh()->tets); !st) {
      log.add("autosave failed: " + st.error().message, true);
      return;
    }
    s.body.tet_mesh_path = "robot.mesh";
    s.body.surface_mesh_path.clear();
  }
  const AutosaveMeta meta{doc.path(), static_cast<double>(doc.revision())};
  if (auto st = write_file_atomic(dir_ + "/robot.json", robot_to_json(s)); !st) {
    log.add("autosave failed: " + st.error().message, true);
    return;
  }
  (void)write_file_atomic(dir_ + "/meta.json", write_fields(meta).dump(2));
}

std::string Autosave::original_path() const {
  auto text = read_file(dir_ + "/meta.json");
  if (!text) return "";
  auto j = parse_json_text(*text, "the autosave's meta.json");
  return j ? read_fields_lenient(*j, AutosaveMeta{}).original_path : "";
}

RecoveryChoice ShowRecoveryModal(const std::string& original, Probe& probe) {
  RecoveryChoice choice = RecoveryChoice::kUndecided;
  ImGui::OpenPopup("Recover unsaved design?");
  if (ImGui::BeginPopupModal("Recover unsaved design?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("Sinew did not close cleanly last time, and a design had unsaved changes.");
    ImGui::Text("Design: %s", original.empty() ? "(never saved)" : original.c_str());
    if (tipped(ImGui::Button("Recover it", ImVec2(140, 0)), "open the autosaved design (it stays unsaved until you save it)")) {
      choice = RecoveryChoice::kRecover;
      ImGui::CloseCurrentPopup();
    }
    probe.item("recovery.recover");
    ImGui::SameLine();
    if (tipped(ImGui::Button("Discard it", ImVec2(140, 0)), "delete the autosaved design and open as usual")) {
      choice = RecoveryChoice::kDiscard;
      ImGui::CloseCurrentPopup();
    }
    probe.item("recovery.discard");
    ImGui::EndPopup();
  }
  return choice;
}

UnsavedChoice ShowUnsavedModal(const std::string& design_name, const std::function<bool()>& save, Probe& probe) {
  UnsavedChoice choice = UnsavedChoice::kUndecided;
  ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes.", design_name.c_str());
    if (tipped(ImGui::Button("Save", ImVec2(110, 0)), "save the design, then go on") && save()) choice = UnsavedChoice::kSave;
    probe.item("unsaved.save");
    ImGui::SameLine();
    if (tipped(ImGui::Button("Don't save", ImVec2(110, 0)), "go on and lose the unsaved changes")) choice = UnsavedChoice::kDiscard;
    probe.item("unsaved.discard");
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(110, 0))) choice = UnsavedChoice::kCancel;
    if (choice != UnsavedChoice::kUndecided) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return choice;
}

}  // namespace sinew::ui
