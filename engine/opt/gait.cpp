#include "opt/gait.hpp"

#include <cmath>

namespace sinew {

Result<Eigen::VectorXd> initial_parameters(const Model& model, const ControlParameterization& param,
                                           const GaitSettings& gait) {
  Eigen::MatrixXd kf = Eigen::MatrixXd::Constant(model.num_motors(), gait.timing.keyframes, gait.initial_value);
  for (const auto& [name, values] : gait.initial_keyframes) {
    int m = -1;
    for (int i = 0; i < model.num_motors(); ++i)
      if (model.motors[i].name == name) m = i;
    if (m < 0) return Error::invalid("gaits." + gait.name + ".initial_keyframes: no motor named '" + name + "'");
    if (static_cast<int>(values.size()) != gait.timing.keyframes)
      return Error::invalid("gaits." + gait.name + ".initial_keyframes." + name + ": expected " +
                            std::to_string(gait.timing.keyframes) + " values");
    for (int j = 0; j < gait.timing.keyframes; ++j) kf(m, j) = values[j];
  }
  return Eigen::VectorXd(param.parameters_from_keyframes(kf).cwiseMax(param.lower_bounds()).cwiseMin(param.upper_bounds()));
}

std::vector<Eigen::Vector3d> target_com(const TargetPath& path, const Eigen::Vector3d& rest, const GaitTiming& timing,
                                        double h) {
  const int K = timing.total_steps();
  std::vector<Eigen::Vector3d> out(K, rest);
  for (int k = timing.prep_steps + 1; k <= K; ++k) {
    const double s = path.speed * (k - timing.prep_steps) * h;  // arc length walked [m]
    Eigen::Vector2d d(0, 0);                                     // (x, z) offset
    switch (path.kind) {
      case TargetPath::Kind::kLine: {
        const double a = path.heading_deg * M_PI / 180;
        d = s * Eigen::Vector2d(std::cos(a), std::sin(a));
        break;
      }
      case TargetPath::Kind::kArc: {
        const double th = s / path.radius, side = path.turn_left ? 1.0 : -1.0;
        d = Eigen::Vector2d(path.radius * std::sin(th), side * path.radius * (1 - std::cos(th)));
        break;
      }
      case TargetPath::Kind::kPolyline: {
        double left = s;
        d = path.polyline.back();
        for (size_t i = 0; i + 1 < path.polyline.size(); ++i) {
          const Eigen::Vector2d seg = path.polyline[i + 1] - path.polyline[i];
          const double len = seg.norm();
          if (left <= len && len > 0) {
            d = path.polyline[i] + seg * (left / len);
            break;
          }
          left -= len;
        }
        break;
      }
    }
    out[k - 1] = rest + Eigen::Vector3d(d.x(), 0, d.y());
  }
  return out;
}

}  // namespace sinew
