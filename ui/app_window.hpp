#pragma once
// The editor's window: GLFW + OpenGL 3.3 core + Dear ImGui, the frame loop and
// its timing. Returns the process exit code.
#include "ui/editor.hpp"

namespace sinew::ui {

int run_editor(const EditorOptions& options);

}  // namespace sinew::ui
