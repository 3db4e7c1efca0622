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

namespace {
// the moves between successive targets in the ground plane (x, z), skipping those that do not move
constexpr double kStill = 1e-12;  // [m]
Eigen::Vector2d ground_move(const std::vector<Eigen::Vector3d>& t, size_t k) {
  return Eigen::Vector2d(t[k].x() - t[k - 1].x(), t[k].z() - t[k - 1].z());
}
// the angle from a to b, in (-pi, pi], positive to the left (+z)
double turn_between(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}
}  // namespace

double target_turn_deg(const std::vector<Eigen::Vector3d>& targets) {
  double turn = 0;
  Eigen::Vector2d last(0, 0);
  for (size_t k = 1; k < targets.size(); ++k) {
    const Eigen::Vector2d d = ground_move(targets, k);
    if (d.norm() <= kStill) continue;
    if (last.norm() > 0) turn += turn_between(last, d);
    last = d;
  }
  return turn * 180 / M_PI;
}

std::vector<Eigen::Vector3d> partly_turned_targets(const std::vector<Eigen::Vector3d>& targets, double fraction) {
  std::vector<Eigen::Vector3d> out = targets;
  double first = 0, turned = 0;  // the first move's direction, and how far the path has turned since [rad]
  Eigen::Vector2d last(0, 0), at(targets.empty() ? 0.0 : targets[0].x(), targets.empty() ? 0.0 : targets[0].z());
  for (size_t k = 1; k < targets.size(); ++k) {
    const Eigen::Vector2d d = ground_move(targets, k);
    if (d.norm() > kStill) {
      if (last.norm() > 0) turned += turn_between(last, d);
      else first = std::atan2(d.y(), d.x());
      last = d;
      const double a = first + fraction * turned;
      at += d.norm() * Eigen::Vector2d(std::cos(a), std::sin(a));
    } else {
      at += d;
    }
    out[k] = Eigen::Vector3d(at.x(), targets[k].y(), at.y());
  }
  return out;
}

}  // namespace sinew
