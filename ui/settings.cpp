#include "ui/settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/atomic_file.hpp"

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
  // a damaged settings file only loses the recent list
  auto j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_object() && j.contains("recent") && j["recent"].is_array())
    for (const auto& r : j["recent"])
      if (r.is_string()) recent_.push_back(r.get<std::string>());
}

void Settings::add_recent(const std::string& path) {
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  recent_.erase(std::remove(recent_.begin(), recent_.end(), abs), recent_.end());
  recent_.insert(recent_.begin(), abs);
  if (recent_.size() > 10) recent_.resize(10);
  (void)save();
}

Status Settings::save() const {
  nlohmann::json j;
  j["recent"] = recent_;
  return write_file_atomic(dir_ + "/settings.json", j.dump(2));
}

}  // namespace sinew::ui
