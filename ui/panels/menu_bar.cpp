// The menu bar: files, edit, view, tools.
#include <filesystem>

#include <imgui.h>

#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

void ShowMenuBar(const MenuBarInput& in, Tool& tool, PanelVisibility& panels, FileDialog& dialog, Probe& probe,
                 Commands& commands) {
  if (!ImGui::BeginMainMenuBar()) return;
  const Document& doc = in.doc;
  const std::string here = doc.path().empty() ? "" : fs::path(doc.path()).parent_path().string();
  const bool has_result = in.shown && in.shown->result;
  const std::string gait = selected_gait_name(doc, in.selection);
  using K = Command::Kind;
  using P = FilePurpose;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New", "Ctrl+N")) commands.push_back({K::kNew, ""});
    if (ImGui::MenuItem("Open robot...", "Ctrl+O")) dialog.open(FileDialog::Mode::kOpen, P::kOpenRobot, "Open robot", {".json"}, here);
    if (ImGui::BeginMenu("Open recent", !in.settings.recent().empty())) {
      for (const auto& r : in.settings.recent())
        if (ImGui::MenuItem(r.c_str())) commands.push_back({K::kOpenRobot, r});
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save", "Ctrl+S")) commands.push_back({K::kSave, ""});
    if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) commands.push_back({K::kSaveAs, ""});
    ImGui::Separator();
    if (ImGui::MenuItem("Import body mesh...", nullptr))
      dialog.open(FileDialog::Mode::kOpen, P::kImportMesh, "Import body mesh", {".obj", ".stl", ".ply", ".off"}, here);
    tip("OBJ, STL, PLY or OFF; you can also drop a file on the window");
    if (ImGui::MenuItem("Open result...", nullptr))
      dialog.open(FileDialog::Mode::kOpen, P::kOpenResult, "Open optimization result", {".json"}, here);
    tip("a result file written by the optimizer (sinew --headless optimize or Save result); it is simulated and shown");
    if (ImGui::MenuItem("Open tracking...", nullptr, false, doc.mesh() != nullptr))
      dialog.open(FileDialog::Mode::kOpen, P::kOpenTracking, "Open tracking", {".csv"}, here);
    probe.item("menu.file.open_tracking");
    tip("markers tracked on the real robot (CSV t,marker,x,y,z, or OptiTrack Motive's export): drawn beside the "
        "simulated markers during playback, and what Calibrate fits to");
    if (ImGui::MenuItem("Open sweep folder...", nullptr))
      dialog.open(FileDialog::Mode::kFolder, P::kOpenSweep, "Open sweep folder", {}, here);
    probe.item("menu.file.open_sweep");
    tip("a sweep's folder (sinew --headless sweep ... --out DIR): its tasks as a sortable table");
    if (ImGui::MenuItem("Save result as...", nullptr, false, has_result))
      dialog.open(FileDialog::Mode::kSave, P::kSaveResult, "Save result", {".json"}, here, gait + "_result.json");
    ImGui::Separator();
    if (ImGui::MenuItem("Export motion (VTU for ParaView)...", nullptr, false, in.shown != nullptr))
      dialog.open(FileDialog::Mode::kFolder, P::kExportVtu, "Export motion to folder", {}, here);
    if (ImGui::MenuItem("Export motor trajectories (CSV)...", nullptr, false, has_result))
      dialog.open(FileDialog::Mode::kSave, P::kExportCsv, "Export motor trajectories", {".csv"}, here, gait + ".csv");
    if (ImGui::MenuItem("Export screenshot (PNG)...", "F12"))
      dialog.open(FileDialog::Mode::kSave, P::kScreenshot, "Save screenshot", {".png"}, here, "screenshot.png");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) commands.push_back({K::kQuit, ""});
    ImGui::EndMenu();
  }
  probe.item("menu.file");
  if (ImGui::BeginMenu("Edit")) {
    const std::string u = "Undo " + doc.undo_label(), r = "Redo " + doc.redo_label();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc.can_undo())) commands.push_back({K::kUndo, ""});
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc.can_redo())) commands.push_back({K::kRedo, ""});
    ImGui::EndMenu();
  }
  probe.item("menu.edit");
  if (ImGui::BeginMenu("View")) {
    for (auto& p : panels.entries()) ImGui::MenuItem(p.name, nullptr, p.open);
    ImGui::Separator();
    if (ImGui::MenuItem("Frame the robot", "F")) commands.push_back({K::kFrameRobot, ""});
    ImGui::EndMenu();
  }
  probe.item("menu.view");
  if (ImGui::BeginMenu("Tools")) {
    if (ImGui::MenuItem("Navigate", "N", tool == Tool::kNavigate)) tool = Tool::kNavigate;
    if (ImGui::MenuItem("Route cable", "C", tool == Tool::kRouteCable)) tool = Tool::kRouteCable;
    if (ImGui::MenuItem("Draw target path", "P", tool == Tool::kDrawPath)) tool = Tool::kDrawPath;
    if (ImGui::MenuItem("Select motor nodes (box)", "B", tool == Tool::kSelectNodes)) tool = Tool::kSelectNodes;
    if (ImGui::MenuItem("Place markers", "M", tool == Tool::kPlaceMarker)) tool = Tool::kPlaceMarker, panels.markers = true;
    if (ImGui::MenuItem("Calibrate...", nullptr, panels.calibrate)) panels.calibrate = !panels.calibrate;
    ImGui::Separator();
    if (ImGui::MenuItem("Start optimization", "F5", false, !in.optimizing)) commands.push_back({K::kStartOptimization, ""});
    if (ImGui::MenuItem("Cancel optimization", "Shift+F5", false, in.optimizing)) commands.push_back({K::kCancelOptimization, ""});
    ImGui::EndMenu();
  }
  probe.item("menu.tools");
  ImGui::TextDisabled("  %s", doc.title().c_str());
  ImGui::EndMainMenuBar();
}

}  // namespace sinew::ui
