// Cable polylines whose consecutive points meet: the fine Puppy's cable routed across
// a shared edge had two points at the same place, a zero-length segment whose
// direction is a null vector's. The cable length had a kink there, so Newton's
// direction was not a descent direction and the line search failed (random in-bounds
// controls, and the shipped walk on the fine Puppy, did not simulate).
#include <gtest/gtest.h>

#include <random>

#include "../test_robots.hpp"
#include "energy/cable.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew {
namespace {

// the same point of the surface, bound once to each of two triangles sharing an edge
TEST(CableSegments, RepeatedPointOnASharedEdgeIsOnePoint) {
  auto robot = testing::make_box_robot();
  const RowMatrixX3i surface = boundary_triangles(robot.mesh);
  // two boundary triangles sharing an edge (a, b)
  int t1 = -1, t2 = -1, a = -1, b = -1;
  for (int i = 0; i < surface.rows() && t2 < 0; ++i)
    for (int j = i + 1; j < surface.rows() && t2 < 0; ++j) {
      int shared[3], n = 0;
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          if (surface(i, p) == surface(j, q)) shared[n++] = surface(i, p);
      if (n == 2) {
        t1 = i, t2 = j, a = shared[0], b = shared[1];
      }
    }
  ASSERT_GE(t2, 0);
  auto on_edge = [&](int t) {  // 0.3 a + 0.7 b in triangle t's own vertex order
    CablePoint p;
    p.triangle = t;
    for (int k = 0; k < 3; ++k) p.barycentric[k] = surface(t, k) == a ? 0.3 : surface(t, k) == b ? 0.7 : 0.0;
    return p;
  };
  CableSpec& c = robot.spec.cables[0];
  const size_t before = c.points.size();
  c.points.insert(c.points.begin() + 1, {on_edge(t1), on_edge(t2)});
  auto model = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->cables[0].point_nodes.size(), before + 1) << "the repeated point is kept once";
}

// one-sided directional derivatives of the cable energy equal the gradient's, also
// where two points coincide (no kink for Newton's line search to stall on)
TEST(CableSegments, LengthIsSmoothWhereTwoPointsMeet) {
  auto robot = testing::make_box_robot();
  auto compiled = testing::compile_or_die(robot.spec, robot.mesh);
  ASSERT_TRUE(compiled);
  Model m = *compiled;
  // a new second point at a body node k that the first point does not use, and a state
  // with node k moved onto the first point: there the segment has zero length, and
  // its length |x_k - p_0| is a cone in x_k
  CableModel& c = m.cables[0];
  const std::array<int, 3> first = c.point_nodes[0];
  int k = 0;
  while (k == first[0] || k == first[1] || k == first[2]) ++k;
  c.point_nodes.insert(c.point_nodes.begin() + 1, std::array<int, 3>{k, k, k});
  c.point_weights.insert(c.point_weights.begin() + 1, Eigen::Vector3d(1, 0, 0));
  c.nodes.push_back(k);
  Eigen::VectorXd x = m.rest_positions();
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) p0 += c.point_weights[0][a] * x.segment<3>(3 * first[a]);
  x.segment<3>(3 * k) = p0;
  Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.01);  // taut
  Eigen::VectorXd g = Eigen::VectorXd::Zero(x.size());
  const double e0 = cable_energy(m, x, u, &g, nullptr);
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd d(x.size());
    for (int i = 0; i < d.size(); ++i) d[i] = n01(rng);
    d *= 1e-3 / d.norm();
    const double h = 1e-8;  // moves node k by 1e-11 m, well inside the smoothing width
    const double forward = (cable_energy(m, x + h * d, u, nullptr, nullptr) - e0) / h;
    const double backward = (e0 - cable_energy(m, x - h * d, u, nullptr, nullptr)) / h;
    EXPECT_NEAR(forward, g.dot(d), 1e-3 * std::abs(g.dot(d)) + 1e-12) << "trial " << trial;
    EXPECT_NEAR(backward, g.dot(d), 1e-3 * std::abs(g.dot(d)) + 1e-12) << "trial " << trial;
  }
}

}  // namespace
}  // namespace sinew
