// The menu bar (files, edit, view, tools), the status bar, the log and help.
#include <filesystem>

#include <imgui.h>

#include "ui/editor.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

void Editor::draw_menu_bar() {
  if (!ImGui::BeginMainMenuBar()) return;
  const std::string here = doc_.path().empty() ? "" : fs::path(doc_.path()).parent_path().string();
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New", "Ctrl+N")) new_design();
    if (ImGui::MenuItem("Open robot...", "Ctrl+O")) dialog_.open(FileDialog::Mode::kOpen, "open", "Open robot", {".json"}, here);
    if (ImGui::BeginMenu("Open recent", !settings_.recent().empty())) {
      for (const auto& r : settings_.recent())
        if (ImGui::MenuItem(r.c_str())) open_robot(r);
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save", "Ctrl+S")) save(false);
    if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) save(true);
    ImGui::Separator();
    if (ImGui::MenuItem("Import body mesh...", nullptr))
      dialog_.open(FileDialog::Mode::kOpen, "import", "Import body mesh", {".obj", ".stl", ".ply", ".off"}, here);
    tip("OBJ, STL, PLY or OFF; you can also drop a file on the window");
    if (ImGui::MenuItem("Open result...", nullptr))
      dialog_.open(FileDialog::Mode::kOpen, "open-result", "Open optimization result", {".json"}, here);
    tip("a result file written by the optimizer (sinew --headless optimize or Save result); it is simulated and shown");
    if (ImGui::MenuItem("Save result as...", nullptr, false, shown_result() && shown_result()->result))
      dialog_.open(FileDialog::Mode::kSave, "save-result", "Save result", {".json"}, here, selected_gait_name() + "_result.json");
    ImGui::Separator();
    if (ImGui::MenuItem("Export motion (VTU for ParaView)...", nullptr, false, shown_result() != nullptr))
      dialog_.open(FileDialog::Mode::kFolder, "export-vtu", "Export motion to folder", {}, here);
    if (ImGui::MenuItem("Export motor trajectories (CSV)...", nullptr, false, shown_result() && shown_result()->result))
      dialog_.open(FileDialog::Mode::kSave, "export-csv", "Export motor trajectories", {".csv"}, here, selected_gait_name() + ".csv");
    if (ImGui::MenuItem("Export screenshot (PNG)...", "F12"))
      dialog_.open(FileDialog::Mode::kSave, "screenshot", "Save screenshot", {".png"}, here, "screenshot.png");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) request_quit();
    ImGui::EndMenu();
  }
  probe_.item("menu.file");
  if (ImGui::BeginMenu("Edit")) {
    const std::string u = "Undo " + doc_.undo_label(), r = "Redo " + doc_.redo_label();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc_.can_undo())) doc_.undo();
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc_.can_redo())) doc_.redo();
    ImGui::EndMenu();
  }
  probe_.item("menu.edit");
  if (ImGui::BeginMenu("View")) {
    for (auto& p : panels()) ImGui::MenuItem(p.name, nullptr, p.open);
    ImGui::Separator();
    if (ImGui::MenuItem("Frame the robot", "F")) frame_robot();
    ImGui::EndMenu();
  }
  probe_.item("menu.view");
  if (ImGui::BeginMenu("Tools")) {
    if (ImGui::MenuItem("Navigate", "N", tool_ == Tool::kNavigate)) tool_ = Tool::kNavigate;
    if (ImGui::MenuItem("Route cable", "C", tool_ == Tool::kRouteCable)) tool_ = Tool::kRouteCable;
    if (ImGui::MenuItem("Draw target path", "P", tool_ == Tool::kDrawPath)) tool_ = Tool::kDrawPath;
    if (ImGui::MenuItem("Select motor nodes (box)", "B", tool_ == Tool::kSelectNodes)) tool_ = Tool::kSelectNodes;
    ImGui::Separator();
    if (ImGui::MenuItem("Start optimization", "F5", false, !job_.busy())) start_optimization(false);
    if (ImGui::MenuItem("Cancel optimization", "Shift+F5", false, job_.busy())) job_.cancel();
    ImGui::EndMenu();
  }
  probe_.item("menu.tools");
  ImGui::TextDisabled("  %s", doc_.title().c_str());
  ImGui::EndMainMenuBar();
}

void Editor::draw_status_bar() {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, d.y - 24));
  ImGui::SetNextWindowSize(ImVec2(d.x, 24));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::Text("tool: %s  |", to_string(tool_));
  ImGui::SameLine();
  if (job_.busy()) {
    ImGui::TextColored(ImVec4(0.5f, 0.9f, 1, 1), "optimizing: %s  |", snapshot_->message.c_str());
    ImGui::SameLine();
  }
  if (!design_problem_.empty() && doc_.mesh()) {
    ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "design: %s  |", design_problem_.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", design_problem_.c_str());
    ImGui::SameLine();
  }
  if (status_error_) ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "%s", status_.c_str());
  else ImGui::TextUnformatted(status_.c_str());
  if (ImGui::IsItemClicked()) show_log_ = true;
  ImGui::End();
}

void Editor::draw_log_panel() {
  if (!begin_panel("Log", &show_log_, 340, 560, 600, 200)) return end_panel();
  if (tipped(ImGui::Button("Clear"), "empty the log")) log_.clear();
  ImGui::BeginChild("log");
  for (const auto& [m, err] : log_) {
    if (err) ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", m.c_str());
    else ImGui::TextWrapped("%s", m.c_str());
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
  end_panel();
}

void Editor::draw_help_window() {
  if (!begin_panel("Help", &show_help_, 360, 60, 520, 420)) return end_panel();
  ImGui::TextWrapped(
      "From a surface mesh to a walking robot:\n"
      "1. File > Import body mesh (or drop a file): check the report, then Tetrahedralize in the Body panel.\n"
      "2. Material: stiffness, Poisson ratio, density; the motor assembly's mass and the nodes that carry it "
      "(a band below the top, or box-select with B).\n"
      "3. Cables: New cable, then click points on the body (tool C). Drag a point to move it along the surface, "
      "Delete removes the selected one. Assign cables to motors in the Motors panel.\n"
      "4. Target path: a line, a turn, or click points on the ground (tool P).\n"
      "5. Optimize: Start (F5). The motion, its COM path and the controls update every iteration.\n"
      "6. Playback: scrub, play (Space), export.\n\n"
      "Camera: right drag orbits, middle drag or Shift + right drag pans, the wheel zooms, F frames the robot.\n"
      "Ctrl+Z / Ctrl+Y undo and redo every design edit. Unsaved work is autosaved and offered back after a crash.");
  end_panel();
}

}  // namespace sinew::ui
