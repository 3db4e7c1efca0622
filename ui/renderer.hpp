#pragma once
// The viewport's OpenGL 3.3 core drawing: lit triangles, lines and round points
// with per-vertex colours, streamed from CPU arrays every frame (the robots here
// have thousands of triangles, not millions). Geometry builders turn polylines
// into tubes so cables and paths read well at any zoom.
#include <array>
#include <vector>

#include <Eigen/Core>

namespace sinew::ui {

struct Vertex {
  float position[3];
  float normal[3];
  float color[4];
};
using Color = std::array<float, 4>;

struct DrawList {
  std::vector<Vertex> triangles;  // lit
  std::vector<Vertex> lines;      // unlit, 1 px
  std::vector<Vertex> points;     // unlit discs of `point_size` px (handles)
  std::vector<Vertex> markers;    // unlit discs of `marker_size` px (node markers)
  float point_size = 9.0f, marker_size = 4.0f;

  void clear() { triangles.clear(), lines.clear(), points.clear(), markers.clear(); }
  void triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Color& color);
  void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Color& color);
  void point(const Eigen::Vector3d& p, const Color& color);
  void marker(const Eigen::Vector3d& p, const Color& color);
  // a tube of radius r along a polyline, with per-segment colours (colors.size() == points - 1,
  // or 1), mitred at its joints; `caps` rounds its ends with spheres
  void tube(const std::vector<Eigen::Vector3d>& polyline, double radius, const std::vector<Color>& colors, bool caps = true);
  void sphere(const Eigen::Vector3d& centre, double radius, const Color& color);
};

class Renderer {
 public:
  Renderer() = default;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  bool init();  // after a GL context exists; false if shaders fail (the message is printed)
  // draws in the current viewport; world transform `model` (incline), then view and projection
  void draw(const DrawList& list, const Eigen::Matrix4d& view_projection, const Eigen::Matrix4d& model);

 private:
  std::vector<Vertex> staging_;  // this frame's geometry, kept to reuse its memory
  unsigned program_ = 0, vao_ = 0, vbo_ = 0;
  int u_mvp_ = -1, u_model_ = -1, u_lit_ = -1, u_point_ = -1;
};

// the viewport's background (glClearColor)
inline constexpr Color kBackground{0.16f, 0.17f, 0.20f, 1.0f};
// WCAG's contrast ratio of two colours' relative luminances (1: none, 21: black on white)
double contrast_ratio(const Color& a, const Color& b);

// colour ramps: blue -> white -> red for t in [-1, 1]; viridis-like for [0, 1]
Color diverging(double t);
Color sequential(double t);

}  // namespace sinew::ui
