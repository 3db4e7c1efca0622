#include "ui/panel_layout.hpp"

#include <algorithm>

namespace sinew::ui {

PanelRect default_panel_rect(const PanelRect& d, bool from_right, const DisplaySize& display) {
  const float design_room = kDesignHeight - kMenuBarHeight - kStatusBarHeight;
  const float room = std::max(1.0f, display.h - kMenuBarHeight - kStatusBarHeight);
  const float sy = room / design_room;
  const float sx = std::clamp(display.w / kDesignWidth, 0.75f, 1.0f);
  PanelRect r;
  r.w = d.w * sx;
  r.h = d.h * sy;
  r.y = kMenuBarHeight + std::max(0.0f, d.y - kMenuBarHeight) * sy;
  r.x = from_right ? display.w - d.x * sx - r.w : d.x;
  return fit_panel(r, display);
}

PanelRect fit_panel(const PanelRect& in, const DisplaySize& display) {
  const float top = kMenuBarHeight, bottom = std::max(top + 1, display.h - kStatusBarHeight);
  PanelRect r = in;
  r.w = std::min(r.w, std::max(1.0f, display.w));
  r.h = std::min(r.h, bottom - top);
  r.x = std::clamp(r.x, 0.0f, std::max(0.0f, display.w - r.w));
  r.y = std::clamp(r.y, top, bottom - r.h);
  return r;
}

}  // namespace sinew::ui
