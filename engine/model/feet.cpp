#include "model/feet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sinew {

Eigen::VectorXd projected_node_areas(const RowMatrixX3i& surface, const Eigen::VectorXd& x) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(x.size() / 3);
  for (int f = 0; f < surface.rows(); ++f) {
    const Eigen::Vector3d p0 = x.segment<3>(3 * surface(f, 0)), p1 = x.segment<3>(3 * surface(f, 1)),
                          p2 = x.segment<3>(3 * surface(f, 2));
    const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
    const double projected = 0.5 * std::abs(e1.z() * e2.x() - e1.x() * e2.z());  // |n_y| of the cross product
    for (int k = 0; k < 3; ++k) a[surface(f, k)] += projected / 3.0;
  }
  return a;
}

std::vector<Foot> find_feet(const RowMatrixX3i& surface, const Eigen::VectorXd& x, double tolerance) {
  const int n = static_cast<int>(x.size() / 3);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<char> low(n, 0), on_surface(n, 0);
  for (int f = 0; f < surface.rows(); ++f)
    for (int k = 0; k < 3; ++k) on_surface[surface(f, k)] = 1;
  for (int i = 0; i < n; ++i) low[i] = on_surface[i] && x[3 * i + 1] <= tolerance;
  for (int f = 0; f < surface.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = surface(f, k), b = surface(f, (k + 1) % 3);
      if (low[a] && low[b]) parent[find(a)] = find(b);
    }
  const Eigen::VectorXd area = projected_node_areas(surface, x);
  std::vector<int> index_of(n, -1);
  std::vector<Foot> feet;
  for (int i = 0; i < n; ++i) {
    if (!low[i]) continue;
    const int r = find(i);
    if (index_of[r] < 0) {
      index_of[r] = static_cast<int>(feet.size());
      feet.emplace_back();
      feet.back().min_xz = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
      feet.back().max_xz = -feet.back().min_xz;
      feet.back().lowest = std::numeric_limits<double>::infinity();
    }
    Foot& ft = feet[index_of[r]];
    const Eigen::Vector3d p = x.segment<3>(3 * i);
    ft.nodes.push_back(i);
    ft.centroid += p;
    ft.area += area[i];
    ft.min_xz = ft.min_xz.cwiseMin(Eigen::Vector2d(p.x(), p.z()));
    ft.max_xz = ft.max_xz.cwiseMax(Eigen::Vector2d(p.x(), p.z()));
    ft.lowest = std::min(ft.lowest, p.y());
  }
  for (Foot& ft : feet) ft.centroid /= static_cast<double>(ft.nodes.size());
  std::stable_sort(feet.begin(), feet.end(), [](const Foot& a, const Foot& b) { return a.area > b.area; });
  return feet;
}

double rest_foot_tolerance(double height) { return std::max(5e-4, 0.01 * height); }

double lifted_foot_tolerance(double height) { return std::max(2e-3, 0.05 * height); }

std::vector<Foot> rest_feet(const RowMatrixX3i& surface, const Eigen::VectorXd& X, bool lifted) {
  double hi = 0;
  for (Eigen::Index i = 1; i < X.size(); i += 3) hi = std::max(hi, X[i]);
  std::vector<Foot> feet = find_feet(surface, X, rest_foot_tolerance(hi));
  if (!lifted) return feet;
  std::vector<char> in_foot(X.size() / 3, 0);
  for (const Foot& f : feet)
    for (int i : f.nodes) in_foot[i] = 1;
  for (Foot& f : find_feet(surface, X, lifted_foot_tolerance(hi))) {
    const bool touches = std::any_of(f.nodes.begin(), f.nodes.end(), [&](int i) { return in_foot[i] != 0; });
    if (!touches) feet.push_back(std::move(f));
  }
  return feet;
}

std::vector<Eigen::Vector2d> convex_hull_xz(std::vector<Eigen::Vector2d> p) {
  // Andrew's monotone chain
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;  // counter-clockwise in (x, z)
}

namespace {
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
}  // namespace

double support_margin(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  if (hull.empty()) return -std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return -(hull[0] - p).norm();
  if (hull.size() == 2) return -segment_distance(p, hull[0], hull[1]);
  double nearest = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const double c = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    if (c < 0) inside = false;
    nearest = std::min(nearest, segment_distance(p, a, b));
  }
  return inside ? nearest : -nearest;
}

Eigen::Vector2d polygon_centroid(const std::vector<Eigen::Vector2d>& h) {
  if (h.empty()) return Eigen::Vector2d::Zero();
  if (h.size() < 3) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : h) c += p;
    return c / static_cast<double>(h.size());
  }
  double A = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& b = h[(i + 1) % h.size()];
    const double w = a.x() * b.y() - b.x() * a.y();
    A += w;
    c += w * (a + b);
  }
  return std::abs(A) > 1e-300 ? Eigen::Vector2d(c / (3 * A)) : h[0];
}

std::vector<int> assembly_nodes_over_feet(const RowMatrixX3d& nodes, const RowMatrixX3i& surface, double band) {
  const int n = static_cast<int>(nodes.rows());
  if (n == 0) return {};
  Eigen::VectorXd x(3 * n);
  const double lowest = nodes.col(1).minCoeff();
  for (int i = 0; i < n; ++i) x.segment<3>(3 * i) = Eigen::Vector3d(nodes(i, 0), nodes(i, 1) - lowest, nodes(i, 2));
  const std::vector<Foot> feet = rest_feet(surface, x);
  std::vector<Eigen::Vector2d> pts;
  for (const Foot& f : feet)
    for (int v : f.nodes) pts.emplace_back(x[3 * v], x[3 * v + 2]);
  const std::vector<Eigen::Vector2d> hull = convex_hull_xz(std::move(pts));
  if (hull.size() < 3) return {};
  const Eigen::Vector2d target = polygon_centroid(hull);
  const double length = nodes.col(0).maxCoeff() - nodes.col(0).minCoeff();
  const double reach = 0.2 * std::max(length, 1e-3);
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < n; ++i)
    if ((Eigen::Vector2d(x[3 * i], x[3 * i + 2]) - target).norm() <= reach) near.emplace_back(-x[3 * i + 1], i);
  if (near.empty()) return {};
  std::sort(near.begin(), near.end());
  const double top = -near.front().first;
  std::vector<int> out;
  for (const auto& [neg_y, i] : near)
    if (-neg_y >= top - band && out.size() < 12) out.push_back(i);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace sinew
