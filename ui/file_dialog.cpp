#include "ui/file_dialog.hpp"

#include <algorithm>
#include <filesystem>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/probe.hpp"
#include "ui/widgets.hpp"

namespace sinew::ui {
namespace fs = std::filesystem;

void FileDialog::open(Mode mode, FilePurpose purpose, std::string title, std::vector<std::string> extensions,
                      std::string start_dir, std::string default_name) {
  mode_ = mode;
  purpose_ = purpose;
  title_ = std::move(title);
  extensions_ = std::move(extensions);
  std::error_code ec;
  // the folder asked for (the design's), else the one used last, else the working folder
  dir_ = !start_dir.empty() ? start_dir : !last_dir_.empty() ? last_dir_ : fs::current_path(ec).string();
  if (!fs::is_directory(dir_, ec)) dir_ = fs::current_path(ec).string();
  name_ = std::move(default_name);
  error_.clear();
  open_ = just_opened_ = true;
  list_directory();
}

bool FileDialog::matches(const std::string& name) const {
  if (extensions_.empty()) return true;
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(extensions_.begin(), extensions_.end(), ext) != extensions_.end();
}

void FileDialog::list_directory() {
  entries_.clear();
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    const bool is_dir = it->is_directory(ec);
    if (is_dir || (mode_ != Mode::kFolder && matches(name))) entries_.push_back({name, is_dir});
  }
  if (ec) error_ = "cannot list " + dir_ + ": " + ec.message();
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return a.is_dir != b.is_dir ? a.is_dir : a.name < b.name;
  });
}

bool FileDialog::draw(Probe& probe, const std::vector<std::string>& recent) {
  if (!open_) return false;
  if (just_opened_) {
    ImGui::OpenPopup(title_.c_str());
    just_opened_ = false;
  }
  bool confirmed = false;
  ImGui::SetNextWindowSize(ImVec2(640, 460), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal(title_.c_str(), &open_)) {
    ImGui::TextUnformatted(dir_.c_str());
    if (tipped(ImGui::Button("Up"), "go to the parent folder")) {
      dir_ = fs::path(dir_).parent_path().string();
      list_directory();
    }
    probe.item("dialog.up");
    ImGui::SameLine();
    if (!extensions_.empty()) {
      std::string exts;
      for (const auto& e : extensions_) exts.append(exts.empty() ? "" : " ").append(e);
      ImGui::TextDisabled("showing %s", exts.c_str());
    }
    ImGui::BeginChild("entries", ImVec2(0, -90), true);
    for (const auto& e : entries_) {
      const std::string label = std::string(e.is_dir ? "[dir] " : "") + e.name;
      if (ImGui::Selectable(label.c_str(), name_ == e.name, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (e.is_dir) {
          if (ImGui::IsMouseDoubleClicked(0) || mode_ == Mode::kFolder) {
            dir_ = (fs::path(dir_) / e.name).string();
            list_directory();
            if (mode_ != Mode::kFolder) name_.clear();
            break;
          }
        } else {
          name_ = e.name;
          if (ImGui::IsMouseDoubleClicked(0) && mode_ == Mode::kOpen) {
            chosen_ = (fs::path(dir_) / name_).string();
            confirmed = true;
          }
        }
      }
    }
    if (mode_ == Mode::kOpen && !recent.empty()) {
      ImGui::Separator();
      ImGui::TextDisabled("recent");
      for (const auto& r : recent)
        if (matches(r) && ImGui::Selectable(r.c_str())) {
          chosen_ = r;
          confirmed = true;
        }
    }
    ImGui::EndChild();
    // a typed name may be a full path
    ImGui::SetNextItemWidth(-120);
    // the name is selected when the field is clicked (and Ctrl+A selects it): typing replaces it
    const bool enter = ImGui::InputText(mode_ == Mode::kFolder ? "folder name" : "file name", &name_,
                                        ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    probe.item("dialog.name");
    if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", error_.c_str());
    const char* ok_label = mode_ == Mode::kOpen ? "Open" : mode_ == Mode::kSave ? "Save" : "Choose";
    if (ImGui::Button(ok_label, ImVec2(100, 0)) || enter) {
      const fs::path typed(name_);
      const fs::path full = typed.is_absolute() ? typed : fs::path(dir_) / typed;
      std::error_code ec;
      if (mode_ == Mode::kFolder) {
        chosen_ = name_.empty() ? dir_ : full.string();
        confirmed = true;
      } else if (name_.empty()) {
        error_ = "type or pick a file name";
      } else if (mode_ == Mode::kOpen && !fs::is_regular_file(full, ec)) {
        error_ = full.string() + " does not exist";
      } else if (mode_ == Mode::kSave && !fs::is_directory(full.parent_path(), ec)) {
        error_ = "folder " + full.parent_path().string() + " does not exist";
      } else {
        chosen_ = full.string();
        if (mode_ == Mode::kSave && !extensions_.empty() && fs::path(chosen_).extension().empty())
          chosen_ += extensions_.front();
        confirmed = true;
      }
    }
    probe.item("dialog.ok");
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) open_ = false;
    probe.item("dialog.cancel");
    if (confirmed) {
      open_ = false;
      last_dir_ = mode_ == Mode::kFolder ? chosen_ : fs::path(chosen_).parent_path().string();
    }
    if (!open_) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return confirmed;
}

}  // namespace sinew::ui
