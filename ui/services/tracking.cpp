// The tracking service (ui/services/tracking.hpp): a tracking file and its markers against the motion's.
#include "ui/services/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sinew::ui {

std::string marker_mismatch(const RobotSpec& spec, const TrackingData& tracking) {
  std::string missing, extra;
  for (const auto& m : spec.markers)
    if (tracking.marker_index(m.name) < 0) missing += (missing.empty() ? "" : ", ") + m.name;
  for (const auto& name : tracking.markers)
    if (std::none_of(spec.markers.begin(), spec.markers.end(), [&](const MarkerSpec& m) { return m.name == name; }))
      extra += (extra.empty() ? "" : ", ") + name;
  if (spec.markers.empty())
    return "the robot has no markers yet: place them on the body (Markers panel, tool M) with the names the "
           "tracking file uses (" + extra + ")";
  std::string out;
  if (!missing.empty()) out += "the tracking file has no marker named " + missing;
  if (!extra.empty()) out += std::string(out.empty() ? "" : "; ") + "the robot has no marker named " + extra;
  if (!out.empty() && missing.size() + extra.size() > 0 &&
      std::all_of(spec.markers.begin(), spec.markers.end(), [&](const MarkerSpec& m) { return tracking.marker_index(m.name) < 0; }))
    out += " (no marker matches: name the robot's markers as the tracking system does)";
  return out;
}

bool Tracking::open(const std::string& file, const RobotSpec& spec, Log& log) {
  auto d = read_tracking_file(file);
  if (!d) {
    log.add("could not open tracking: " + d.error().message, true);
    return false;
  }
  data = std::make_shared<const TrackingData>(std::move(*d));
  path = file;
  check(spec);
  char what[200];
  std::snprintf(what, sizeof what, ": %zu markers, %d frames over %.2f s", data->markers.size(), data->frames(),
                data->frames() > 0 ? data->times.back() - data->times.front() : 0.0);
  log.add("opened tracking " + file + what);
  if (!mismatch.empty()) log.add("tracking markers: " + mismatch, true);
  return true;
}

void Tracking::check(const RobotSpec& spec) { mismatch = data ? marker_mismatch(spec, *data) : std::string(); }

void Tracking::clear() {
  data.reset();
  path.clear();
  mismatch.clear();
}

std::optional<Eigen::Vector3d> tracked_position(const TrackingData& d, int column, double t) {
  if (column < 0 || column >= static_cast<int>(d.markers.size()) || d.times.empty()) return std::nullopt;
  const auto at = [&](int f) -> std::optional<Eigen::Vector3d> {
    if (!d.seen(f, column)) return std::nullopt;
    return Eigen::Vector3d(d.positions.block<1, 3>(f, 3 * column).transpose());
  };
  const double eps = 1e-9;
  if (t < d.times.front() - eps || t > d.times.back() + eps) return std::nullopt;
  const auto hi_it = std::lower_bound(d.times.begin(), d.times.end(), t);
  const int hi = static_cast<int>(std::min<std::ptrdiff_t>(hi_it - d.times.begin(), d.frames() - 1));
  if (std::abs(d.times[hi] - t) <= eps || hi == 0) return at(hi);
  const int lo = hi - 1;
  const auto a = at(lo), b = at(hi);
  if (!a || !b) return std::nullopt;
  const double s = (t - d.times[lo]) / (d.times[hi] - d.times[lo]);
  return Eigen::Vector3d((1 - s) * *a + s * *b);
}

MarkerComparison compare_markers(const Model& model, const Eigen::VectorXd& x, int step, const TrackingData* tracking) {
  MarkerComparison c;
  const int n = static_cast<int>(model.markers.size());
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    c.simulated.push_back(marker_position(model, i, x));
    std::optional<Eigen::Vector3d> seen;
    if (tracking) seen = tracked_position(*tracking, tracking->marker_index(model.markers[i].name), step * model.time_step);
    if (seen) {
      sum += (*seen - c.simulated.back()).squaredNorm();
      ++c.compared;
    }
    c.tracked.push_back(seen);
  }
  c.rms_m = c.compared > 0 ? std::sqrt(sum / c.compared) : 0.0;
  return c;
}

}  // namespace sinew::ui
