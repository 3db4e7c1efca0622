// Motor hardware: the set-points the motors would be sent for the shown motion
// (zero-slack u_post -> spool angle -> encoder counts, checked against limits).
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "motors/motor_map.hpp"
#include "ui/editor.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

void Editor::draw_hardware_panel() {
  if (!begin_panel("Motor hardware", &show_hardware_, 340, 420, 560, 300)) return end_panel();
  const OptimizationSnapshot* s = shown_result();
  const RobotSpec& spec = doc_.spec();
  if (!s || !s->result) {
    ImGui::TextWrapped("No finished result: optimize a gait (or open a result) to see what the motors would be sent.");
    end_panel();
    return;
  }
  const auto& rec = *s->result;
  const int k = std::clamp(frame_ - 1, 0, static_cast<int>(rec.controls_post.rows()) - 1);
  ImGui::Text("set-points at step %d (zero-slack u_post)", k + 1);
  if (ImGui::BeginTable("setpoints", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    for (const char* h : {"motor", "address", "channel", "u_post [mm]", "encoder counts"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (int m = 0; m < static_cast<int>(rec.motor_names.size()); ++m) {
      MotorHardware hw;
      hw.address = static_cast<std::uint8_t>(0x80 + m / 2);
      hw.channel = 1 + m % 2;
      if (m < static_cast<int>(spec.motors.size())) {
        hw.spool_radius = spec.motors[m].spool_radius;
        hw.min_contraction = spec.motors[m].min_contraction;
        hw.max_contraction = spec.motors[m].max_contraction;
      }
      const double u = rec.controls_post(k, m);
      const auto counts = contraction_to_counts(hw, u, rec.motor_names[m]);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(rec.motor_names[m].c_str());
      ImGui::TableNextColumn();
      ImGui::Text("0x%02X", hw.address);
      ImGui::TableNextColumn();
      ImGui::Text("M%d", hw.channel);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", u * 1e3);
      ImGui::TableNextColumn();
      if (counts) ImGui::Text("%d", *counts);
      else ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "refused: %s", counts.error().message.c_str());
    }
    ImGui::EndTable();
  }
  end_panel();
}

}  // namespace sinew::ui
