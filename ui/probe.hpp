#pragma once
// Test automation: with SINEW_UI_PROBE=<file> the editor writes, a few times a
// second, where its named widgets are on screen, the camera, and a summary of
// its state, so a GUI test can drive it with real pointer and key events
// (xdotool) without guessing pixel positions. Off (and free) otherwise.
#include <map>
#include <string>

#include <Eigen/Core>

#include "common/json_archive.hpp"

namespace sinew::ui {

class Probe {
 public:
  explicit Probe(std::string path) : path_(std::move(path)) {}
  bool enabled() const { return !path_.empty(); }
  // the rectangle of the last ImGui item, under a stable id
  void item(const std::string& id);
  void rect(const std::string& id, double x0, double y0, double x1, double y1);
  void camera(const Eigen::Matrix4d& view, const Eigen::Matrix4d& projection, const Eigen::Matrix4d& model, int width,
              int height);
  Json& state() { return state_; }
  // writes the file (atomically) at most every `interval` seconds
  void flush(double now, double interval = 0.1);

 private:
  std::string path_;
  Json items_ = Json::object(), camera_, state_ = Json::object();
  double last_ = -1e9;
  long frame_ = 0;
};

}  // namespace sinew::ui
