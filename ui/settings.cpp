#include "ui/settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.hpp"
#include "common/json_archive.hpp"

namespace sinew::ui {

Settings::Settings(std::string dir) : dir_(std::move(dir)) {
  if (dir_.empty()) {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    const char* home = std::getenv("HOME");
    dir_ = xdg && *xdg ? std::string(xdg) + "/sinew" : std::string(home ? home : ".") + "/.config/sinew";
  }
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  std::ifstream in(dir_ + "/settings.json");
  if (!in) return;
  std::stringstream ss;
  ss << in.rdbuf();
  // lenient (JSON errors, unknown keys, a damaged field): the editor starts with what is readable
  record_ = read_fields_lenient(Json::parse(ss.str(), nullptr, false), SettingsRecord{});
}

void Settings::add_recent(const std::string& path) {
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  std::vector<std::string>& recent = record_.recent;
  recent.erase(std::remove(recent.begin(), recent.end(), abs), recent.end());
  recent.insert(recent.begin(), abs);
  if (recent.size() > 10) recent.resize(10);
  (void)save();
}

Status Settings::save() const {
  return write_file_atomic(dir_ + "/settings.json", write_fields(record_).dump(2));
}

}  // namespace sinew::ui
