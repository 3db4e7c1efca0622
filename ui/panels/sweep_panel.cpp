// Sweep: a sweep folder (sinew --headless sweep ... --out DIR) as a sortable
// table, one row per task: its parameter values, its state and its figures.
// Choosing a row (double-click, or Open) opens that task's robot and its result.
#include <filesystem>
#include <string>

#include <imgui.h>

#include "sweep/sweep_folder.hpp"
#include "ui/panels/panels.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {

namespace fs = std::filesystem;

void ShowSweepPanel(SweepView& view, FileDialog& dialog, Probe& probe, Commands& commands) {
  view.poll();
  if (!begin_panel("Sweep", &view.open, 332, 420, 596, 355, false)) return end_panel();
  if (tipped(ImGui::Button("Open folder..."), "a sweep's folder (sinew --headless sweep SWEEP.json --out DIR)"))
    dialog.open(FileDialog::Mode::kFolder, FilePurpose::kOpenSweep, "Open sweep folder", {}, view.dir);
  probe.item("sweep.open");
  ImGui::SameLine();
  ImGui::BeginDisabled(view.dir.empty());
  if (tipped(ImGui::Button("Reload"), "read the tasks' states and results again (a sweep may still be running)"))
    view.load(view.dir);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::TextDisabled("%s", view.dir.empty() ? "no folder" : view.dir.c_str());
  if (view.loading()) ImGui::TextDisabled("reading the tasks' states and results...");
  if (!view.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "%s", view.error.c_str());
  if (!view.table) return end_panel();
  const SweepTable& t = *view.table;
  ImGui::Text("%d tasks: %d done, %d failed, %d running, %d not run", static_cast<int>(t.rows.size()),
              t.count(TaskState::kDone), t.count(TaskState::kFailed), t.count(TaskState::kRunning),
              t.count(TaskState::kMissing) + t.count(TaskState::kInterrupted));

  const int columns = sweep_column_count(t);
  const ImGuiTableFlags flags = ImGuiTableFlags_Sortable | ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders |
                                ImGuiTableFlags_ScrollX | ImGuiTableFlags_ScrollY | ImGuiTableFlags_Resizable |
                                ImGuiTableFlags_SizingFixedFit;
  const float footer = ImGui::GetFrameHeightWithSpacing();
  if (ImGui::BeginTable("sweep_table", columns, flags, ImVec2(0, -footer))) {
    ImGui::TableSetupScrollFreeze(1, 1);
    for (int c = 0; c < columns; ++c)
      ImGui::TableSetupColumn(sweep_column_name(t, c).c_str(), c == 0 ? ImGuiTableColumnFlags_DefaultSort : 0);
    ImGui::TableHeadersRow();
    if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs(); specs && specs->SpecsDirty) {
      if (specs->SpecsCount > 0) {
        view.sort_column = specs->Specs[0].ColumnIndex;
        view.sort_descending = specs->Specs[0].SortDirection == ImGuiSortDirection_Descending;
      }
      view.order = sorted_sweep_rows(t, view.sort_column, view.sort_descending);
      specs->SpecsDirty = false;
    }
    for (int i : view.order) {
      const SweepRow& row = t.rows[static_cast<size_t>(i)];
      ImGui::TableNextRow();
      for (int c = 0; c < columns; ++c) {
        ImGui::TableSetColumnIndex(c);
        const std::string text = sweep_cell_text(t, row, c);
        if (c == 0) {
          if (ImGui::Selectable(text.c_str(), view.selected == i,
                                ImGuiSelectableFlags_SpanAllColumns | ImGuiSelectableFlags_AllowDoubleClick)) {
            view.selected = i;
            if (ImGui::IsMouseDoubleClicked(0)) commands.push_back({Command::Kind::kOpenSweepTask, row.robot_file});
          }
          if (probe.enabled()) probe.item("sweep.row." + std::to_string(row.index));
        } else if (sweep_column_name(t, c) == "status" && row.state == TaskState::kFailed) {
          ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "%s", text.c_str());
        } else {
          ImGui::TextUnformatted(text.c_str());
        }
      }
    }
    ImGui::EndTable();
  }
  probe.item("sweep.table");
  const bool has_row = view.selected >= 0 && view.selected < static_cast<int>(t.rows.size());
  ImGui::BeginDisabled(!has_row);
  if (tipped(ImGui::Button("Open task"), "open the chosen task's robot file, and its result when it is done (or double-click a row)"))
    commands.push_back({Command::Kind::kOpenSweepTask, t.rows[static_cast<size_t>(view.selected)].robot_file});
  ImGui::EndDisabled();
  probe.item("sweep.open_task");
  if (has_row) {
    const SweepRow& row = t.rows[static_cast<size_t>(view.selected)];
    ImGui::SameLine();
    ImGui::TextDisabled("task %d: %s", row.index, row.reason.empty() ? fs::path(row.robot_file).parent_path().c_str() : row.reason.c_str());
  }
  end_panel();
}

}  // namespace sinew::ui
