#include "mesh/surface_query.hpp"

#include <Eigen/Geometry>
#include <limits>

namespace sinew {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, std::array<double, 3>& bary) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5), written out here
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) { bary = {1, 0, 0}; return a; }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) { bary = {0, 1, 0}; return b; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    bary = {1 - v, v, 0};
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) { bary = {0, 0, 1}; return c; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    bary = {1 - w, 0, w};
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary = {0, 1 - w, w};
    return b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  bary = {1 - v - w, v, w};
  return a + ab * v + ac * w;
}

SurfacePoint closest_surface_point(const RowMatrixX3d& nodes, const RowMatrixX3i& tris, const Eigen::Vector3d& p) {
  SurfacePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int f = 0; f < tris.rows(); ++f) {
    std::array<double, 3> bary;
    const Eigen::Vector3d q = closest_point_on_triangle(p, nodes.row(tris(f, 0)).transpose(),
                                                        nodes.row(tris(f, 1)).transpose(),
                                                        nodes.row(tris(f, 2)).transpose(), bary);
    const double d = (q - p).norm();
    if (d < best.distance) {
      best = {f, bary, q, d};
    }
  }
  return best;
}

std::optional<SurfacePoint> ray_cast_surface(const RowMatrixX3d& nodes, const RowMatrixX3i& tris,
                                             const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  std::optional<SurfacePoint> hit;
  double best_t = std::numeric_limits<double>::infinity();
  for (int f = 0; f < tris.rows(); ++f) {
    const Eigen::Vector3d a = nodes.row(tris(f, 0)).transpose(), b = nodes.row(tris(f, 1)).transpose(),
                          c = nodes.row(tris(f, 2)).transpose();
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    const Eigen::Vector3d pv = dir.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-18) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d tv = origin - a;
    const double u = tv.dot(pv) * inv;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = dir.dot(qv) * inv;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(qv) * inv;
    if (t <= 0 || t >= best_t) continue;
    best_t = t;
    hit = SurfacePoint{f, {1 - u - v, u, v}, origin + t * dir, t};
  }
  return hit;
}

Eigen::Vector3d surface_point_position(const RowMatrixX3i& tris, int f, const std::array<double, 3>& bary,
                                       const Eigen::VectorXd& x) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) p += bary[a] * x.segment<3>(3 * tris(f, a));
  return p;
}

}  // namespace sinew
