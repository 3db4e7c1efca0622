#include "ui/camera.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace sinew::ui {

Eigen::Vector3d Camera::eye() const {
  const double c = std::cos(pitch);
  return target + distance * Eigen::Vector3d(c * std::sin(yaw), std::sin(pitch), c * std::cos(yaw));
}

Eigen::Matrix4d Camera::view() const {
  const Eigen::Vector3d e = eye();
  const Eigen::Vector3d f = (target - e).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  // near and far planes scale with the distance so small robots and wide shots both work
  const double n = distance * 0.01, f = distance * 100.0;
  const double t = 1.0 / std::tan(fov_y / 2);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2 * f * n / (n - f);
  p(3, 2) = -1;
  return p;
}

void Camera::orbit(double dx, double dy) {
  yaw -= dx * 0.008;
  pitch = std::clamp(pitch + dy * 0.008, -1.45, 1.45);
}

void Camera::pan(double dx, double dy, double viewport_height) {
  const Eigen::Matrix4d v = view();
  const Eigen::Vector3d s = v.block<1, 3>(0, 0).transpose(), u = v.block<1, 3>(1, 0).transpose();
  const double scale = 2 * distance * std::tan(fov_y / 2) / std::max(viewport_height, 1.0);
  target += (-dx * s + dy * u) * scale;
}

void Camera::zoom(double notches) { distance = std::clamp(distance * std::pow(0.88, notches), 1e-3, 1e3); }

void Camera::frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  target = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-3);
  distance = radius / std::sin(fov_y / 2) * 1.1;
}

void Camera::ray(double px, double py, double width, double height, Eigen::Vector3d& origin,
                 Eigen::Vector3d& dir) const {
  const double aspect = width / std::max(height, 1.0);
  const double ndc_x = 2 * px / width - 1, ndc_y = 1 - 2 * py / height;
  const double t = std::tan(fov_y / 2);
  const Eigen::Matrix4d v = view();
  const Eigen::Vector3d s = v.block<1, 3>(0, 0).transpose(), u = v.block<1, 3>(1, 0).transpose(),
                        f = -v.block<1, 3>(2, 0).transpose();
  origin = eye();
  dir = (f + ndc_x * t * aspect * s + ndc_y * t * u).normalized();
}

bool Camera::project(const Eigen::Vector3d& p, double width, double height, Eigen::Vector2d& pixel) const {
  const Eigen::Vector4d c = projection(width / std::max(height, 1.0)) * view() * p.homogeneous();
  if (c.w() <= 0) return false;
  pixel = {(c.x() / c.w() + 1) * 0.5 * width, (1 - c.y() / c.w()) * 0.5 * height};
  return true;
}

}  // namespace sinew::ui
