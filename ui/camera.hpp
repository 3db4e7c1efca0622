#pragma once
// Orbit camera of the viewport: it circles a target point at a distance, with
// yaw about +y (up) and pitch above the ground. Matrices are OpenGL style
// (right-handed view, clip z in [-1, 1]); pixel coordinates have their origin
// at the top left of the window.
#include <Eigen/Core>

namespace sinew::ui {

struct Camera {
  Eigen::Vector3d target{0.0, 0.03, 0.0};  // [m]
  double yaw = 0.7;                        // [rad] about +y
  double pitch = 0.5;                      // [rad] above the horizon
  double distance = 0.45;                  // [m]
  double fov_y = 0.75;                     // [rad]

  Eigen::Vector3d eye() const;
  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection(double aspect) const;

  // mouse interaction: pixel deltas; wheel notches
  void orbit(double dx, double dy);
  void pan(double dx, double dy, double viewport_height);
  void zoom(double notches);
  // fits a bounding box in view, keeping the direction
  void frame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

  // the ray through pixel (px, py) of a width x height viewport, in world coordinates
  void ray(double px, double py, double width, double height, Eigen::Vector3d& origin, Eigen::Vector3d& dir) const;
  // pixel position of a world point (false if behind the camera)
  bool project(const Eigen::Vector3d& p, double width, double height, Eigen::Vector2d& pixel) const;
};

}  // namespace sinew::ui
