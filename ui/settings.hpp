#pragma once
// What the editor remembers between sessions, in its config directory
// (~/.config/sinew by default): recent files, the last project, the window
// layout (imgui.ini), and the autosave of an unsaved design.
#include <string>
#include <vector>

#include "common/field.hpp"
#include "common/result.hpp"

namespace sinew::ui {

// settings.json: read leniently (a damaged file loses what is damaged, never the editor's start)
struct SettingsRecord {
  std::vector<std::string> recent;  // most recent first
  bool operator==(const SettingsRecord&) const = default;
};
template <class V, FieldsOf<SettingsRecord> T>
void visit_fields(V& v, T& s) {
  v(Field("recent").named("Recent files"), s.recent);
}

class Settings {
 public:
  explicit Settings(std::string dir);  // "" picks $XDG_CONFIG_HOME/sinew or ~/.config/sinew
  const std::string& dir() const { return dir_; }
  std::string layout_path() const { return dir_ + "/imgui.ini"; }
  std::string autosave_dir() const { return dir_ + "/autosave"; }

  const std::vector<std::string>& recent() const { return record_.recent; }
  void add_recent(const std::string& path);  // most recent first, 10 at most
  std::string last_project() const { return record_.recent.empty() ? "" : record_.recent.front(); }
  Status save() const;

 private:
  std::string dir_;
  SettingsRecord record_;
};

}  // namespace sinew::ui
