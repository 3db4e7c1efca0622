#pragma once
// Where the floating panels go at any window size, without ImGui. Their places are designed
// at 1280 x 800 (the right column: Target path, Optimize and Playback stacked from the menu
// bar to the status bar); at another size a panel keeps its side (a right-column panel stays
// against the right edge), its top and height scale with the room between the menu bar and
// the status bar (a stack stays a stack), and its width shrinks with a narrower window (to
// three quarters at most); and it always fits inside that room.
namespace sinew::ui {

inline constexpr float kMenuBarHeight = 20, kStatusBarHeight = 24;
inline constexpr float kDesignWidth = 1280, kDesignHeight = 800;  // where the default places are designed

struct PanelRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool operator==(const PanelRect&) const = default;
};
struct DisplaySize {
  float w = kDesignWidth, h = kDesignHeight;
  bool operator==(const DisplaySize&) const = default;
};

// `design` is the panel's place at 1280 x 800, its x from the right edge when from_right
PanelRect default_panel_rect(const PanelRect& design, bool from_right, const DisplaySize& display);
// the rectangle moved and shrunk to lie within the room (below the menu bar, above the status bar)
PanelRect fit_panel(const PanelRect& r, const DisplaySize& display);

}  // namespace sinew::ui
