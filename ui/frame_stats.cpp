// Frame-time statistics as JSON: percentiles per series and phase.
#include "ui/frame_stats.hpp"

#include <algorithm>

#include "common/json_archive.hpp"

namespace sinew::ui {

std::string FrameStats::to_json() const {
  auto percentiles = [](std::vector<double> v, Json& j) {
    j["frames"] = v.size();
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    auto pct = [&](double p) { return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))] * 1e3; };
    j["p50_ms"] = pct(0.5);
    j["p99_ms"] = pct(0.99);
    j["max_ms"] = v.back() * 1e3;
  };
  auto summary = [&](const Series& s) {
    Json j;
    percentiles(s.frame, j["frame"]);
    percentiles(s.interval, j["interval"]);
    const std::pair<const char*, double FramePhases::*> fields[] = {
        {"ui", &FramePhases::ui}, {"scene", &FramePhases::scene}, {"imgui_gl", &FramePhases::imgui_gl}, {"swap", &FramePhases::swap}};
    for (const auto& [name, field] : fields) {
      std::vector<double> p;
      for (const auto& f : s.phases) p.push_back(f.*field);
      percentiles(p, j["phases"][name]);
      j["phases"][name].erase("frames");
    }
    return j;
  };
  Json j;
  j["idle"] = summary(idle);
  j["optimizing"] = summary(optimizing);
  j["optimizer_iteration_seconds"] = iteration_seconds;
  return j.dump(2);
}

}  // namespace sinew::ui
