#pragma once
// What the user is doing, apart from the design itself (ui/document.hpp): the
// tool, the selection, what the viewport shows, the playback clock and which
// panels are open. Plain data owned by the Editor; panels get the parts they edit.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sinew::ui {

enum class Tool { kNavigate, kRouteCable, kDrawPath, kSelectNodes, kPlaceMarker };
const char* to_string(Tool tool);

enum class BodyColoring { kPlain, kStrain };

struct Selection {
  int cable = -1, point = -1, motor = -1, marker = -1;  // indices into the spec, -1 for none
  std::string gait = "walk";               // the gait the path, gait and optimize panels work on
  void clear_design() { cable = point = motor = marker = -1; }
};

// a drag in the viewport that outlives one frame
struct ViewportDrag {
  int cable_point = -1;  // the point of the selected cable being dragged, -1 for none
  bool box = false;      // box-selecting motor nodes
  Eigen::Vector2d box_start{0, 0}, box_end{0, 0};
};

struct ViewOptions {
  bool show_tets = false, show_cut = false;
  double cut_height = 0.5;  // fraction of the body's z extent shown in cut-away
  BodyColoring coloring = BodyColoring::kStrain;
  bool color_cables_by_tension = true;
};

// the shown motion's clock, in simulated time
struct Playback {
  int frame = 0;
  bool playing = false;
  double speed = 1.0, accum = 0.0;
  bool loop = true;
  // advances by `real_seconds` of wall time over a motion of `frames` states `time_step` apart
  void advance(double real_seconds, double time_step, int frames);
};

// the left column's layout this frame (ui/widgets.hpp: begin_column, begin_column_panel)
struct PanelColumn {
  float y = 0, bottom = 0;  // the next panel's top; the room's bottom (the status bar's top)
};

// the panels shown (the View menu); their order is the self-test's
struct PanelVisibility {
  bool body = true, material = true, cables = true, motors = true, path = true, gait = false, optimize = true,
       playback = true, hardware = false, log = false, help = false, markers = false, calibrate = false,
       fields = false;
  struct Entry {
    const char* name;
    bool* open;
  };
  std::vector<Entry> entries();
};

struct EditorState {
  Tool tool = Tool::kNavigate;
  Selection selection;
  ViewportDrag drag;
  ViewOptions view;
  Playback playback;
  PanelVisibility panels;
  PanelColumn column;  // the left column's layout, started each frame
  std::string field_filter;  // the All fields panel's filter
};

}  // namespace sinew::ui
