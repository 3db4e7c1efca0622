// The editor's self test (--self-test): every panel and menu opened and closed, GL errors counted.
#include "ui/editor.hpp"

#include <cstdio>

#include <GL/gl.h>

namespace sinew::ui {

// opens and closes every panel and menu, a few frames each; any GL error fails it
void Editor::run_self_test_step() {
  auto all = state_.panels.entries();
  const int per_panel = 4;
  const int n = static_cast<int>(all.size());
  const int step = self_test_step_++;
  if (step == 0)
    for (auto& p : all) *p.open = false;
  const int panel = step / per_panel, phase = step % per_panel;
  if (panel < n) {
    *all[panel].open = phase < 2;  // two frames open, two closed
    if (phase == 0) std::printf("self-test: panel %s\n", all[panel].name);
  } else if (panel == n) {
    for (auto& p : all) *p.open = true;  // everything at once
    state_.tool = static_cast<Tool>(phase % 5);
  } else if (panel == n + 1) {
    for (auto& p : all) *p.open = false;
  } else {
    self_test_done_ = true;
  }
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    std::printf("self-test: GL error 0x%x at step %d\n", e, step);
    ++self_test_failures_;
  }
}

}  // namespace sinew::ui
