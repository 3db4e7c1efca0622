#pragma once
// The keys the editor's shortcuts use, as the window reported them (a press
// shorter than a frame still counts). Named after Dear ImGui's ImGuiKey; the
// ImGui this builds with (1.86) has no ImGuiKey for F5, F12 or most letters
// (they came in 1.87), so the window (ui/app_window.cpp) translates its
// platform's codes to these and nothing past it sees a GLFW code.
#include <vector>

namespace sinew::ui {

enum class Key { kNone, kEscape, kSpace, kDelete, kBackspace, kF5, kF12, kB, kC, kF, kM, kN, kO, kP, kQ, kS, kY, kZ };

struct KeyPress {
  Key key = Key::kNone;
  bool ctrl = false, shift = false;
};

// the presses since the last frame
class KeyPresses {
 public:
  void add(KeyPress k) { presses_.push_back(k); }
  void clear() { presses_.clear(); }
  bool empty() const { return presses_.empty(); }
  // pressed with Ctrl held (ctrl) or without it
  bool pressed(Key key, bool ctrl = false) const {
    for (const KeyPress& p : presses_)
      if (p.key == key && p.ctrl == ctrl) return true;
    return false;
  }
  bool pressed_with_shift(Key key) const {
    for (const KeyPress& p : presses_)
      if (p.key == key && p.shift) return true;
    return false;
  }

 private:
  std::vector<KeyPress> presses_;
};

}  // namespace sinew::ui
