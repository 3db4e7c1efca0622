// The viewport's geometry builders (no GL needed): tubes along polylines.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "ui/renderer.hpp"

namespace sinew::ui {
namespace {

Eigen::Vector3d position(const Vertex& v) { return {v.position[0], v.position[1], v.position[2]}; }

// distance from p to the polyline
double distance_to(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& p) {
  double best = 1e30;
  for (size_t i = 0; i + 1 < poly.size(); ++i) {
    const Eigen::Vector3d d = poly[i + 1] - poly[i];
    const double s = std::clamp((p - poly[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - poly[i] - s * d).norm());
  }
  return best;
}

TEST(Tube, AStraightPathSampledFinelyIsOneSegment) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i <= 200; ++i) line.emplace_back(0.001 * i, 0, 0.0005 * i);
  DrawList with_caps, without;
  with_caps.tube(line, 5e-4, {{0, 1, 0, 1}});
  without.tube(line, 5e-4, {{0, 1, 0, 1}}, false);
  EXPECT_EQ(without.triangles.size(), 8u * 6u);  // 8 sides, two triangles each
  EXPECT_GT(with_caps.triangles.size(), without.triangles.size());
  for (const Vertex& v : without.triangles) EXPECT_NEAR(distance_to(line, position(v)), 5e-4, 1e-6);
}

TEST(Tube, ACornerIsMitredWithoutGapsOrPinching) {
  const double r = 1e-3;
  const std::vector<Eigen::Vector3d> corner{{0, 0, 0}, {0.01, 0, 0}, {0.01, 0.01, 0}};
  DrawList L;
  L.tube(corner, r, {{1, 1, 1, 1}}, false);
  ASSERT_EQ(L.triangles.size(), 2u * 8u * 6u);  // two segments share the ring at the corner
  for (const Vertex& v : L.triangles) {
    const Eigen::Vector3d p = position(v);
    // every vertex is on the tube's surface: radius r from the path, or on the mitre
    // plane at the corner, where the ring is stretched by at most 1/cos(45 degrees)
    EXPECT_GE(distance_to(corner, p), r * (1 - 1e-6));
    if ((p - corner[1]).norm() < 2 * r) {
      EXPECT_LE((p - corner[1]).norm(), r * std::sqrt(2.0) + 1e-9);
    }
    const Eigen::Vector3d n(v.normal[0], v.normal[1], v.normal[2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);
  }
}

TEST(Tube, ColourChangesKeepTheirPoints) {
  std::vector<Eigen::Vector3d> line;
  std::vector<Color> colors;
  for (int i = 0; i <= 10; ++i) line.emplace_back(0.001 * i, 0, 0);
  for (int i = 0; i < 10; ++i) colors.push_back(i < 5 ? Color{1, 0, 0, 1} : Color{0, 0, 1, 1});
  DrawList L;
  L.tube(line, 1e-4, colors, false);
  ASSERT_EQ(L.triangles.size(), 2u * 8u * 6u);  // straight, but split where the colour changes
  EXPECT_EQ(L.triangles.front().color[0], 1.0f);
  EXPECT_EQ(L.triangles.back().color[2], 1.0f);
}

TEST(Tube, DegeneratePolylinesDrawNothingOrADot) {
  DrawList L;
  L.tube({}, 1e-3, {});
  EXPECT_TRUE(L.triangles.empty());
  L.tube({{0, 0, 0}, {0, 0, 0}}, 1e-3, {}, false);
  EXPECT_TRUE(L.triangles.empty());
  L.tube({{0, 0, 0}, {0, 0, 0}}, 1e-3, {});
  EXPECT_FALSE(L.triangles.empty());  // a sphere where the cable would be
  // a full reversal does not produce NaN
  DrawList R;
  R.tube({{0, 0, 0}, {1e-2, 0, 0}, {0, 0, 0}}, 1e-3, {}, false);
  for (const Vertex& v : R.triangles)
    for (float c : v.position) EXPECT_TRUE(std::isfinite(c));
}

}  // namespace
}  // namespace sinew::ui
