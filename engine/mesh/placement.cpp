// Contact and size kept through meshing (placement.hpp): simplification, the wrap and
// TetGen may shorten a body a little and lift a foot off the ground; this puts both back.
#include "mesh/placement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"

namespace sinew {
namespace {

double horizontal_extent_of(const RowMatrixX3d& v) {
  if (v.rows() == 0) return 0.0;
  const Eigen::RowVector3d size = v.colwise().maxCoeff() - v.colwise().minCoeff();
  return std::max(size.x(), size.z());
}

double tet_volume6(const RowMatrixX3d& x, const RowMatrixX4i& t, Eigen::Index i) {
  const Eigen::Vector3d p0 = x.row(t(i, 0)).transpose();
  return (x.row(t(i, 1)).transpose() - p0).dot((x.row(t(i, 2)).transpose() - p0).cross(x.row(t(i, 3)).transpose() - p0));
}

std::string mm(double metres) {
  char buf[48];
  if (!std::isfinite(metres)) return "(no node near it)";
  std::snprintf(buf, sizeof buf, "%.2f mm", metres * 1000.0);
  return buf;
}

}  // namespace

std::vector<std::vector<int>> ground_regions(const SurfaceMesh& surface, double tolerance) {
  const auto& V = surface.vertices;
  std::vector<int> ground;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (V(i, 1) <= tolerance) ground.push_back(static_cast<int>(i));
  if (ground.empty()) return {};
  std::vector<int> parent(static_cast<size_t>(V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  auto on_ground = [&](int v) { return V(v, 1) <= tolerance; };
  for (Eigen::Index f = 0; f < surface.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = surface.triangles(f, k), b = surface.triangles(f, (k + 1) % 3);
      if (a >= 0 && b >= 0 && a < V.rows() && b < V.rows() && on_ground(a) && on_ground(b)) parent[root(a)] = root(b);
    }
  // points closer than 1% of the size are one contact (a foot touching at two nearby places)
  const double near = 0.01 * (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  if (ground.size() <= 4000)
    for (size_t i = 0; i < ground.size(); ++i)
      for (size_t j = i + 1; j < ground.size(); ++j)
        if ((V.row(ground[i]) - V.row(ground[j])).norm() < near) parent[root(ground[i])] = root(ground[j]);
  std::vector<std::vector<int>> regions;
  std::vector<int> region_of(static_cast<size_t>(V.rows()), -1);
  for (int v : ground) {
    const int r = root(v);
    if (region_of[r] < 0) {
      region_of[r] = static_cast<int>(regions.size());
      regions.emplace_back();
    }
    regions[region_of[r]].push_back(v);
  }
  return regions;
}

void keep_placement(TetMesh& mesh, const SurfaceMesh& reference, const PlacementOptions& options,
                    PlacementReport* report_out) {
  PlacementReport rep;
  if (mesh.nodes.rows() == 0 || reference.vertices.rows() == 0) {
    if (report_out) *report_out = rep;
    return;
  }
  RowMatrixX3d& x = mesh.nodes;
  const Eigen::Vector3d ref_lo = reference.vertices.colwise().minCoeff().transpose(),
                        ref_hi = reference.vertices.colwise().maxCoeff().transpose();
  rep.reference_length = horizontal_extent_of(reference.vertices);
  rep.length_before = horizontal_extent_of(x);

  // the size: scaled about the bottom centre, then centred where the reference is
  {
    const Eigen::Vector3d lo = x.colwise().minCoeff().transpose(), hi = x.colwise().maxCoeff().transpose();
    const Eigen::Vector3d pivot(0.5 * (lo.x() + hi.x()), lo.y(), 0.5 * (lo.z() + hi.z()));
    const double s = rep.length_before > 0 && rep.reference_length > 0 ? rep.reference_length / rep.length_before : 1.0;
    const Eigen::Vector3d target(0.5 * (ref_lo.x() + ref_hi.x()), options.on_ground ? 0.0 : ref_lo.y(),
                                 0.5 * (ref_lo.z() + ref_hi.z()));
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      x.row(i) = (target + s * (x.row(i).transpose() - pivot)).transpose();
  }

  if (options.on_ground) {
    // each region of the reference on the ground: its lowest boundary node nearby back onto y = 0
    const RowMatrixX3i boundary = boundary_triangles(mesh);
    std::vector<char> on_boundary(static_cast<size_t>(x.rows()), 0);
    for (Eigen::Index f = 0; f < boundary.rows(); ++f)
      for (int k = 0; k < 3; ++k) on_boundary[boundary(f, k)] = 1;
    std::vector<std::vector<int>> node_tets(static_cast<size_t>(x.rows()));
    for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t)
      for (int k = 0; k < 4; ++k) node_tets[mesh.tets(t, k)].push_back(static_cast<int>(t));
    const double diagonal = (ref_hi - ref_lo).norm();
    const double radius = 0.01 * diagonal;  // how far sideways a region's node may have gone
    const double max_snap = options.max_snap > 0 ? options.max_snap : 0.02 * diagonal;
    for (const auto& region : ground_regions(reference, options.ground_tolerance)) {
      PlacementReport::Region r;
      for (int v : region) r.centre += reference.vertices.row(v).transpose();
      r.centre /= static_cast<double>(region.size());
      // the boundary nodes above the region (within `radius` sideways of one of its points), lowest first
      std::vector<std::pair<double, int>> nearby;
      for (Eigen::Index n = 0; n < x.rows(); ++n) {
        if (!on_boundary[n] || x(n, 1) > max_snap) continue;
        for (int v : region) {
          const double dx = x(n, 0) - reference.vertices(v, 0), dz = x(n, 2) - reference.vertices(v, 2);
          if (dx * dx + dz * dz <= radius * radius) {
            nearby.push_back({x(n, 1), static_cast<int>(n)});
            break;
          }
        }
      }
      std::sort(nearby.begin(), nearby.end());
      r.height_before = r.height_after = nearby.empty() ? std::numeric_limits<double>::infinity() : nearby[0].first;
      // moved down: the lowest node whose tets all keep most of their volume
      for (size_t c = 0; c < nearby.size() && c < 8 && r.height_after > 1e-9; ++c) {
        const int n = nearby[c].second;
        const double old_y = x(n, 1);
        std::vector<double> before;
        for (int t : node_tets[n]) before.push_back(tet_volume6(x, mesh.tets, t));
        x(n, 1) = 0.0;
        bool ok = true;
        for (size_t i = 0; i < before.size() && ok; ++i) ok = tet_volume6(x, mesh.tets, node_tets[n][i]) > 0.2 * before[i];
        if (ok) r.height_after = 0.0;
        else x(n, 1) = old_y;
      }
      rep.regions.push_back(r);
    }
    // back on the ground
    const double lowest = x.col(1).minCoeff();
    x.col(1).array() -= lowest;
    for (auto& r : rep.regions)
      if (std::isfinite(r.height_after)) r.height_after = std::max(0.0, r.height_after - lowest);
  }
  rep.length_after = horizontal_extent_of(x);
  if (report_out) *report_out = rep;
}

std::string PlacementReport::summary() const {
  std::string s;
  char buf[160];
  std::snprintf(buf, sizeof buf, "length %.1f mm after meshing, scaled to %.1f mm (the surface's)", 1000 * length_before,
                1000 * length_after);
  s += buf;
  if (!regions.empty()) {
    // (appended piece by piece: GCC 12 warns falsely on "literal" + std::string temporaries here)
    s += "; ";
    s += std::to_string(regions.size());
    s += " ground contacts, lowest node above the ground before -> after:";
    for (size_t i = 0; i < regions.size(); ++i) {
      s += i ? ", " : " ";
      s += mm(regions[i].height_before);
      s += " -> ";
      s += mm(regions[i].height_after);
    }
  }
  return s;
}

}  // namespace sinew
