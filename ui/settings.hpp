#pragma once
// What the editor remembers between sessions, in its config directory
// (~/.config/sinew by default): recent files, the last project, the window
// layout (imgui.ini), and the autosave of an unsaved design.
#include <string>
#include <vector>

#include "common/result.hpp"

namespace sinew::ui {

class Settings {
 public:
  explicit Settings(std::string dir);  // "" picks $XDG_CONFIG_HOME/sinew or ~/.config/sinew
  const std::string& dir() const { return dir_; }
  std::string layout_path() const { return dir_ + "/imgui.ini"; }
  std::string autosave_dir() const { return dir_ + "/autosave"; }

  const std::vector<std::string>& recent() const { return recent_; }
  void add_recent(const std::string& path);  // most recent first, 10 at most
  std::string last_project() const { return recent_.empty() ? "" : recent_.front(); }
  Status save() const;

 private:
  std::string dir_;
  std::vector<std::string> recent_;
};

}  // namespace sinew::ui
