#pragma once
// The panels, one free function each (Dear ImGui's ShowExampleAppX(bool* p_open)
// shape): each gets the state and services it reads or edits, and nothing else.
// What only the editor can do (open a file over unsaved work, quit, frame the
// camera) a panel asks for with a Command, run after the panels.
#include <string>
#include <vector>

#include "job/optimization_job.hpp"
#include "sweep/collect.hpp"
#include "ui/document.hpp"
#include "ui/editor_state.hpp"
#include "ui/file_dialog.hpp"
#include "ui/probe.hpp"
#include "ui/services.hpp"
#include "ui/settings.hpp"

namespace sinew::ui {

struct Command {
  enum class Kind {
    kNew, kOpenRobot, kSave, kSaveAs, kQuit, kUndo, kRedo, kFrameRobot,
    kStartOptimization, kContinueOptimization, kCancelOptimization,
    kAcceptDesign, kDiscardDesign,  // a finished co-design's cables: replace the design's, or drop them
    kOpenSweepTask,
  };
  Kind kind;
  std::string path;  // kOpenRobot; kOpenSweepTask: the task's robot file (its result.json beside it)
};
using Commands = std::vector<Command>;

// [SECTION] ui/panels/panel_helpers.cpp (the look several panels share: ui/panels/panel_helpers.hpp)
// the folder of the design's file, "" if it was never saved (file dialogs start there)
std::string design_folder(const Document& doc);

// the gait the panels work on: the selected one, else "walk", else the first
std::string selected_gait_name(const Document& doc, const Selection& selection);
GaitSettings selected_gait(const Document& doc, const Selection& selection);

// [SECTION] ui/panels/menu_bar.cpp
struct MenuBarInput {
  const Document& doc;
  const Settings& settings;
  const Selection& selection;
  const OptimizationSnapshot* shown;
  bool optimizing;
};
void ShowMenuBar(const MenuBarInput& in, Tool& tool, PanelVisibility& panels, FileDialog& dialog, Probe& probe,
                 Commands& commands);

// [SECTION] ui/panels/status_bar.cpp
void ShowStatusBar(Tool tool, const Log& log, const OptimizationSnapshot& snapshot, bool optimizing,
                   const Document& doc, const std::string& design_problem, bool* show_log);

// [SECTION] ui/panels/log_panel.cpp
void ShowLogPanel(bool* open, Log& log);

// [SECTION] ui/panels/help_window.cpp
void ShowHelpWindow(bool* open);

// [SECTION] ui/panels/body_panel.cpp
// the left column's panels (Body, Material, Cables, Motors) place themselves in `column` (ui/widgets.hpp)
void ShowBodyPanel(bool* open, PanelColumn& column, const Document& doc, Meshing& meshing, StandCheck& stand, ViewOptions& view,
                   FileDialog& dialog, Probe& probe, Log& log);

// [SECTION] ui/panels/material_panel.cpp
void ShowMaterialPanel(bool* open, PanelColumn& column, Document& doc, Tool& tool, const Model* design_model);

// [SECTION] ui/panels/cables_panel.cpp
void ShowCablesPanel(bool* open, PanelColumn& column, Document& doc, Selection& selection, Tool& tool, Probe& probe, Log& log);

// [SECTION] ui/panels/motors_panel.cpp
void ShowMotorsPanel(bool* open, PanelColumn& column, Document& doc, Selection& selection, Probe& probe);

// [SECTION] ui/panels/path_panel.cpp
void ShowPathPanel(bool* open, Document& doc, Selection& selection, Tool& tool, Probe& probe, Log& log);

// [SECTION] ui/panels/gait_panel.cpp
void ShowGaitPanel(bool* open, Document& doc, const Selection& selection, Probe& probe, Log& log);

// [SECTION] ui/panels/optimize_panel.cpp
// `result`: the finished result whose verdict is shown (an opened file's own record), if any
// optimize_cables: the "Optimize the cables too" checkbox; design_pending: a finished co-design's
// cables wait to be accepted or discarded (Optimization::design_pending)
void ShowOptimizePanel(bool* open, const Document& doc, const Selection& selection, const OptimizationSnapshot& snapshot,
                       const ResultRecord* result, bool busy, bool* show_gait, bool* optimize_cables, bool design_pending,
                       Probe& probe, Commands& commands);

// [SECTION] ui/panels/playback_panel.cpp
// `settling`: the motion shown is the stand check's settling, not a gait
void ShowPlaybackPanel(bool* open, Document& doc, const Selection& selection, const OptimizationSnapshot* shown,
                       bool settling, Playback& playback, ViewOptions& view, FileDialog& dialog, Probe& probe, Log& log,
                       const Tracking& tracking);

// [SECTION] ui/panels/hardware_panel.cpp
void ShowHardwarePanel(bool* open, const Document& doc, const OptimizationSnapshot* shown, int frame, Motors& motors,
                       Probe& probe, Log& log);

// [SECTION] ui/panels/all_fields_panel.cpp
// every field of the robot file (damping, the friction law, the simulation block, ...), drawn
// from the field lists with a filter; each edit one undo step
void ShowAllFieldsPanel(bool* open, Document& doc, std::string& filter, Probe& probe);

// [SECTION] ui/panels/markers_panel.cpp
void ShowMarkersPanel(bool* open, Document& doc, Selection& selection, Tool& tool, const Tracking& tracking,
                      Probe& probe);

// [SECTION] ui/panels/calibrate_panel.cpp
void ShowCalibratePanel(bool* open, Document& doc, Calibration& cal, const Tracking& tracking,
                        const OptimizationSnapshot* shown, FileDialog& dialog, Probe& probe, Log& log);

// [SECTION] ui/panels/sweep_panel.cpp
// a sweep folder shown as a table (its own open flag: opened by File > Open sweep folder)
void ShowSweepPanel(SweepView& view, FileDialog& dialog, Probe& probe, Commands& commands);

}  // namespace sinew::ui
