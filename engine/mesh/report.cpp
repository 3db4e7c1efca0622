// Surface validation: topology (open, non-manifold, inconsistently oriented
// edges), degenerate and duplicate faces, duplicate vertices, parts, the enclosed
// signed volume, and self-intersections (self_intersection.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"
#include "mesh/self_intersection.hpp"

namespace sinew {
namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

SurfaceReport analyze_surface(const SurfaceMesh& surface, const SurfaceCheckOptions& options) {
  SurfaceReport r;
  const auto& V = surface.vertices;
  const auto& F = surface.triangles;
  r.vertices = static_cast<int>(V.rows());
  r.triangles = static_cast<int>(F.rows());
  if (V.rows() > 0) {
    r.bbox_min = V.colwise().minCoeff().transpose();
    r.bbox_max = V.colwise().maxCoeff().transpose();
  }
  // volume about the box centre: the same for a closed surface, but with far less cancellation
  const Eigen::Vector3d centre = 0.5 * (r.bbox_min + r.bbox_max);

  struct HalfEdge {
    int lo, hi;
    bool forward;  // lo -> hi in the triangle's order
    bool operator<(const HalfEdge& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
  };
  std::vector<HalfEdge> edges;
  edges.reserve(static_cast<size_t>(F.rows()) * 3);
  double volume6 = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const bool in_range = a >= 0 && b >= 0 && c >= 0 && a < V.rows() && b < V.rows() && c < V.rows();
    if (!in_range || a == b || b == c || a == c) {
      ++r.degenerate_triangles;  // not a triangle at all: left out of the edge analysis
      continue;
    }
    const Eigen::Vector3d pa = V.row(a).transpose() - centre, pb = V.row(b).transpose() - centre,
                          pc = V.row(c).transpose() - centre;
    const Eigen::Vector3d n = (pb - pa).cross(pc - pa);
    const double longest2 = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
    if (n.norm() <= 1e-12 * longest2) ++r.degenerate_triangles;
    volume6 += pa.dot(pb.cross(pc));
    const std::array<int, 3> t{a, b, c};
    for (int k = 0; k < 3; ++k) {
      const int u = t[k], w = t[(k + 1) % 3];
      edges.push_back({std::min(u, w), std::max(u, w), u < w});
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    int forward = 0;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) {
      forward += edges[j].forward ? 1 : 0;
      ++j;
    }
    const size_t uses = j - i;
    if (uses == 1) ++r.open_edges;
    else if (uses >= 3) ++r.non_manifold_edges;
    else if (forward != 1) ++r.inconsistent_edges;
    if (uses != 2) r.problem_edges.push_back({edges[i].lo, edges[i].hi});
    i = j;
  }
  r.signed_volume = volume6 / 6.0;
  r.closed = r.triangles > 0 && r.open_edges == 0 && r.non_manifold_edges == 0;
  r.outward = r.closed && r.signed_volume > 0.0;
  r.inside_out = r.closed && r.signed_volume < 0.0;
  const double diagonal = (r.bbox_max - r.bbox_min).norm();
  r.zero_volume = r.closed && !(std::abs(r.signed_volume) > 1e-12 * diagonal * diagonal * diagonal);

  // vertices at the same position (sorted by coordinates)
  std::vector<int> order(static_cast<size_t>(V.rows()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto position_less = [&V](int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (V(a, k) != V(b, k)) return V(a, k) < V(b, k);
    return false;
  };
  std::sort(order.begin(), order.end(), position_less);
  for (size_t i = 1; i < order.size(); ++i)
    if (!position_less(order[i - 1], order[i])) ++r.duplicate_vertices;

  // repeated triangles (same vertex set, either orientation), and edge-connected parts
  std::vector<std::array<int, 3>> sorted;
  sorted.reserve(static_cast<size_t>(F.rows()));
  std::vector<int> parent(static_cast<size_t>(V.rows()));
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto root = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<bool> touched(static_cast<size_t>(V.rows()), false);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::array<int, 3> t{F(f, 0), F(f, 1), F(f, 2)};
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= V.rows() || t[1] >= V.rows() || t[2] >= V.rows()) continue;
    for (int k = 0; k < 3; ++k) {
      touched[t[k]] = true;
      parent[root(t[k])] = root(t[(k + 1) % 3]);
    }
    std::sort(t.begin(), t.end());
    sorted.push_back(t);
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i] == sorted[i - 1]) ++r.duplicate_triangles;
  for (size_t v = 0; v < parent.size(); ++v)
    if (touched[v] && root(static_cast<int>(v)) == static_cast<int>(v)) ++r.components;

  if (options.self_intersections) detail::find_self_intersections(surface, options, r);
  return r;
}

std::string SurfaceReport::summary() const {
  std::string s = std::to_string(vertices) + " vertices, " + std::to_string(triangles) + " triangles\n";
  if (vertices > 0) {
    const Eigen::Vector3d size = bbox_max - bbox_min;
    s += "bounding box " + fmt("%.6g", size.x()) + " x " + fmt("%.6g", size.y()) + " x " + fmt("%.6g", size.z()) +
         " m, from (" + fmt("%.6g", bbox_min.x()) + ", " + fmt("%.6g", bbox_min.y()) + ", " +
         fmt("%.6g", bbox_min.z()) + ")\n";
  }
  if (triangles == 0) s += "no triangles: the surface is empty\n";
  if (degenerate_triangles > 0)
    s += std::to_string(degenerate_triangles) + " degenerate (zero-area) triangles: remove them in your mesh tool\n";
  if (open_edges > 0)
    s += std::to_string(open_edges) + " open edges (holes in the surface): close the holes so the part is watertight\n";
  if (non_manifold_edges > 0)
    s += std::to_string(non_manifold_edges) +
         " non-manifold edges (shared by three or more triangles): separate the touching parts\n";
  if (inconsistent_edges > 0)
    s += std::to_string(inconsistent_edges) +
         " edges between triangles of opposite orientation: recompute consistent normals\n";
  if (duplicate_vertices > 0)
    s += std::to_string(duplicate_vertices) + " duplicate vertices (same position): weld them (repair_surface does)\n";
  if (duplicate_triangles > 0)
    s += std::to_string(duplicate_triangles) + " duplicate triangles: remove them (repair_surface does)\n";
  if (components > 1) s += std::to_string(components) + " separate parts\n";
  if (self_intersections > 0)
    s += std::to_string(self_intersections) + (self_intersections_capped ? "+" : "") +
         " pairs of crossing triangles (first: " + std::to_string(first_intersection[0]) + " and " +
         std::to_string(first_intersection[1]) +
         "): the surface intersects itself; union the overlapping parts or repair it in your mesh tool\n";
  else if (!self_intersections_checked && triangles > 1)
    s += "self-intersections not checked (too many candidate pairs)\n";
  if (closed) {
    s += "closed surface, enclosed volume " + fmt("%.6g", signed_volume) + " m^3\n";
    if (inside_out) s += "the surface is inside out (normals point inward): repair_surface turns it outward\n";
    if (zero_volume) s += "the surface encloses no volume (flat or folded onto itself)\n";
  } else if (triangles > 0) {
    s += "not closed: the volume " + fmt("%.6g", signed_volume) + " m^3 is meaningless\n";
  }
  return s;
}

}  // namespace sinew
