// Motor hardware: connect to the RoboClaw controllers (or a dry run), see what
// they report, jog a motor, play the shown result on the robot, and stop: the
// Stop button and the Escape key always stop every motor. Before connecting, the
// set-points the motors would be sent (zero-slack u_post -> encoder counts,
// checked against the limits) are shown for the current step.
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "motors/motor_map.hpp"
#include "motors/motor_session.hpp"
#include "motors/result_trajectory.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace {

const char* state_name(MotorSnapshot::State s) {
  switch (s) {
    case MotorSnapshot::State::kDisconnected: return "disconnected";
    case MotorSnapshot::State::kConnecting: return "connecting";
    case MotorSnapshot::State::kIdle: return "connected";
    case MotorSnapshot::State::kJogging: return "jogging";
    case MotorSnapshot::State::kPlaying: return "playing";
    case MotorSnapshot::State::kFailed: return "failed";
  }
  return "?";
}

}  // namespace

void ShowHardwarePanel(bool* open, const Document& doc, const OptimizationSnapshot* shown, int frame, Motors& motors,
                       Probe& probe, Log& log) {
  if (!begin_panel("Motor hardware", open, 340, 380, 580, 390)) return end_panel();
  const RobotSpec& spec = doc.spec();
  if (motors.port.empty()) motors.port = spec.serial.port, motors.baud = spec.serial.baud;

  // the stop is first and never disabled
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.75f, 0.12f, 0.1f, 1));
  if (tipped(ImGui::Button("STOP ALL MOTORS (Esc)", ImVec2(-1, 30)), "stop every motor now (Esc does the same, whatever has the focus)")) motors.stop();
  ImGui::PopStyleColor();
  probe.item("hardware.stop");

  const MotorSnapshot snap = motors.session ? motors.session->snapshot() : MotorSnapshot{};
  const bool connected = snap.state == MotorSnapshot::State::kIdle || snap.state == MotorSnapshot::State::kJogging ||
                         snap.state == MotorSnapshot::State::kPlaying;
  ImGui::BeginDisabled(connected || snap.state == MotorSnapshot::State::kConnecting);
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("port", &motors.port);
  tip("the serial device of the controllers, e.g. /dev/ttyACM0 (USB) or /dev/ttyS0");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  ImGui::InputInt("baud", &motors.baud, 0);
  tip("packet-serial baud rate set on the controllers (USB ports ignore it)");
  ImGui::SameLine();
  ImGui::Checkbox("dry run", &motors.dry_run);
  tip("no device: every packet that would be sent is recorded instead");
  ImGui::EndDisabled();
  if (!connected) {
    if (tipped(ImGui::Button("Connect"), "open the serial port, read each controller's firmware, set its serial timeout and zero the encoders") && !spec.motors.empty()) {
      // the session is made for the design's motors as they are now
      motors.session = std::make_unique<MotorSession>(motors_from_robot(spec));
      motors.revision = doc.revision();
      motors.session->connect(motors.port, motors.baud, motors.dry_run);
    }
    probe.item("hardware.connect");
    tip("reads each controller's firmware, sets its serial timeout (the motors stop by themselves if Sinew goes "
        "silent) and zeroes the encoders: put the robot in its assembly pose first");
  } else {
    if (tipped(ImGui::Button("Disconnect"), "stop every motor and close the serial port")) motors.session->disconnect();
  }
  ImGui::SameLine();
  ImGui::Text("%s %s", state_name(snap.state), snap.port.c_str());
  if (!snap.last_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "%s", snap.last_error.c_str());
  if (connected && motors.revision != doc.revision())
    ImGui::TextColored(ImVec4(1, 0.75f, 0.3f, 1), "the design changed since connecting: reconnect to use its wiring");
  for (const auto& c : snap.controllers) ImGui::TextDisabled("0x%02X: %s", c.address, c.firmware.c_str());

  // per motor: wiring, encoder, jog; the set-point of the shown step
  const auto hw = motors.session ? motors.session->motors() : motors_from_robot(spec);
  const ResultRecord* rec = shown && shown->result ? shown->result.get() : nullptr;
  const int k = rec ? std::clamp(frame - 1, 0, static_cast<int>(rec->controls_post.rows()) - 1) : 0;
  if (ImGui::BeginTable("motors", 6, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    for (const char* h : {"motor", "controller", "encoder", "jog", "u_post [mm]", "set-point"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (int m = 0; m < static_cast<int>(hw.size()); ++m) {
      ImGui::PushID(m);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(m < static_cast<int>(spec.motors.size()) ? spec.motors[m].name.c_str() : "?");
      ImGui::TableNextColumn();
      ImGui::Text("0x%02X M%d", hw[m].address, hw[m].channel);
      ImGui::TableNextColumn();
      if (m < static_cast<int>(snap.encoders.size())) ImGui::Text("%d", snap.encoders[m]);
      else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      ImGui::BeginDisabled(snap.state != MotorSnapshot::State::kIdle);
      if (tipped(ImGui::SmallButton("-1 mm"), "let out 1 mm of this motor's cable")) motors.session->jog(m, -0.001);
      ImGui::SameLine();
      if (tipped(ImGui::SmallButton("+1 mm"), "pull in 1 mm of this motor's cable")) motors.session->jog(m, 0.001);
      ImGui::EndDisabled();
      ImGui::TableNextColumn();
      if (rec && m < rec->controls_post.cols()) {
        ImGui::Text("%.2f", rec->controls_post(k, m) * 1e3);
        ImGui::TableNextColumn();
        const auto counts = contraction_to_counts(hw[m], rec->controls_post(k, m), rec->motor_names[m]);
        if (counts) ImGui::Text("%d", *counts);
        else ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "refused");
        if (!counts && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", counts.error().message.c_str());
      } else {
        ImGui::TextDisabled("-");
        ImGui::TableNextColumn();
        ImGui::TextDisabled("-");
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }

  // play the shown result on the robot
  section("play");
  ImGui::SetNextItemWidth(100);
  ImGui::InputInt("cycles", &motors.cycles);
  motors.cycles = std::clamp(motors.cycles, 1, 1000);
  tip("the preparatory phase once, then the cyclic phase this many times");
  ImGui::SameLine();
  ImGui::BeginDisabled(!rec || snap.state != MotorSnapshot::State::kIdle);
  if (tipped(ImGui::Button("Play on the robot"), "send the shown result to the motors, step by step (u_post: the zero-slack controls); STOP or Esc stops it")) {
    auto traj = trajectory_from_result(*rec);
    if (!traj) {
      log.add("cannot play: " + traj.error().message, true);
    } else {
      PlaybackPlanOptions po;
      po.cycles = motors.cycles;
      auto plan = make_playback_plan(*traj, motors.session->motors(), po);
      if (!plan) log.add("not played (nothing was sent): " + plan.error().message, true);
      else {
        motors.session->play(std::move(*plan));
        log.add("playing '" + rec->gait_name + "' on the motors");
      }
    }
  }
  probe.item("hardware.play");
  ImGui::EndDisabled();
  if (!rec) ImGui::TextDisabled("no finished result to play: optimize a gait or open a result");
  if (snap.state == MotorSnapshot::State::kPlaying && snap.steps > 0)
    ImGui::ProgressBar(float(snap.step) / float(snap.steps), ImVec2(-1, 0),
                       (std::to_string(snap.step) + " / " + std::to_string(snap.steps)).c_str());
  if (snap.last_playback) {
    const auto& r = *snap.last_playback;
    ImGui::Text("last run: %d of %d steps, %s", r.steps_sent, r.steps_planned, r.message.c_str());
    double worst = 0;
    for (const auto& t : r.tracking) worst = std::max(worst, t.max_mm);
    if (!r.tracking.empty()) ImGui::Text("worst tracking error %.2f mm", worst);
  }
  end_panel();
}

}  // namespace sinew::ui
