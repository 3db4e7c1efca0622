#pragma once
// The look several panels share: warning colours and wrapped coloured text. (The
// design's folder and the selected gait, which the editor uses too, are in panels.hpp.)
#include <string>

#include <imgui.h>

namespace sinew::ui {

inline const ImVec4 kWarn(1, 0.75f, 0.3f, 1), kBad(1, 0.4f, 0.35f, 1), kGood(0.6f, 1, 0.6f, 1);

void wrapped_colored(const ImVec4& color, const std::string& text);

}  // namespace sinew::ui
