// The All fields panel: every field of the robot file, from its field lists.
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/field_widgets.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void ShowAllFieldsPanel(bool* open, Document& doc, std::string& filter, Probe& probe) {
  if (!begin_panel("All fields", open, 355, 60, 420, 560, true)) return end_panel();
  ImGui::InputTextWithHint("##filter", "filter (a key or a label: damping, friction, time_step)", &filter);
  probe.item("fields.filter");
  tip("shows the fields whose file path or label contains this text");
  ImGui::Separator();
  ImGui::BeginChild("fields");
  edit_all_fields(doc, filter);
  ImGui::EndChild();
  end_panel();
}

}  // namespace sinew::ui
