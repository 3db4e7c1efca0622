// The editor's state (ui/editor_state.hpp): names, the panel list, the playback clock.
#include "ui/editor_state.hpp"

#include <algorithm>

namespace sinew::ui {

const char* to_string(Tool tool) {
  switch (tool) {
    case Tool::kNavigate: return "navigate";
    case Tool::kRouteCable: return "route-cable";
    case Tool::kDrawPath: return "draw-path";
    case Tool::kSelectNodes: return "select-nodes";
    case Tool::kPlaceMarker: return "place-marker";
  }
  return "?";
}

std::vector<PanelVisibility::Entry> PanelVisibility::entries() {
  return {{"Body", &body},         {"Material", &material}, {"Cables", &cables},
          {"Motors", &motors},     {"Target path", &path},  {"Gait", &gait},
          {"Optimize", &optimize}, {"Playback", &playback}, {"Motor hardware", &hardware},
          {"Markers", &markers},   {"Calibrate", &calibrate}, {"All fields", &fields},
          {"Log", &log},           {"Help", &help}};
}

void Playback::advance(double real_seconds, double time_step, int frames) {
  if (playing && frames > 1) {
    accum += real_seconds * speed;
    while (accum >= time_step) {
      accum -= time_step;
      if (++frame >= frames) {
        frame = loop ? 0 : frames - 1;
        if (!loop) playing = false;
      }
    }
  }
  frame = std::clamp(frame, 0, std::max(frames - 1, 0));
}

}  // namespace sinew::ui
