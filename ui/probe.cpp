#include "ui/probe.hpp"

#include <imgui.h>

#include "common/atomic_file.hpp"

namespace sinew::ui {

void Probe::item(const std::string& id) {
  if (!enabled()) return;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  rect(id, a.x, a.y, b.x, b.y);
}

void Probe::rect(const std::string& id, double x0, double y0, double x1, double y1) {
  if (!enabled()) return;
  items_[id] = {x0, y0, x1, y1};
}

void Probe::camera(const Eigen::Matrix4d& view, const Eigen::Matrix4d& projection, const Eigen::Matrix4d& model, int width,
                   int height) {
  if (!enabled()) return;
  auto flat = [](const Eigen::Matrix4d& m) {
    std::vector<double> v;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) v.push_back(m(r, c));
    return v;
  };
  camera_ = {{"view", flat(view)}, {"projection", flat(projection)}, {"model", flat(model)}, {"width", width}, {"height", height}};
}

void Probe::flush(double now, double interval) {
  ++frame_;
  if (!enabled() || now - last_ < interval) return;
  last_ = now;
  Json j;
  j["frame"] = frame_;
  j["items"] = items_;
  j["camera"] = camera_;
  j["state"] = state_;
  (void)write_file_atomic(path_, j.dump(1));
  items_ = Json::object();  // only what was drawn since the last write
}

}  // namespace sinew::ui
