// The safe surface repairs: weld duplicate vertices, drop triangles that collapse or
// repeat, orient each part consistently (and outward when it is closed), and drop
// vertices no triangle uses. No vertex moves, except onto a weld partner.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <queue>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"
#include "mesh/wrap.hpp"

namespace sinew {

SurfaceMesh repair_surface(const SurfaceMesh& surface, const RepairOptions& options, RepairReport* report_out) {
  RepairReport rep;
  const auto& V = surface.vertices;
  const int nv = static_cast<int>(V.rows());

  // weld: exact positions, or positions on the same cell of a tolerance grid
  std::vector<int> remap(static_cast<size_t>(nv));
  for (int i = 0; i < nv; ++i) remap[i] = i;
  if (options.weld_vertices && nv > 0) {
    const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    const double tol = std::isfinite(options.weld_tolerance) && options.weld_tolerance > 0
                           ? options.weld_tolerance * diagonal
                           : 0.0;
    std::map<std::array<double, 3>, int> first;
    for (int i = 0; i < nv; ++i) {
      std::array<double, 3> key{V(i, 0), V(i, 1), V(i, 2)};
      if (!(std::isfinite(key[0]) && std::isfinite(key[1]) && std::isfinite(key[2]))) continue;
      if (tol > 0)
        for (double& k : key) k = std::round(k / tol);
      auto [it, inserted] = first.emplace(key, i);
      if (!inserted) {
        remap[i] = it->second;
        ++rep.welded_vertices;
      }
    }
  }

  // triangles over the welded vertices, without collapsed or repeated ones
  std::vector<std::array<int, 3>> tris;
  tris.reserve(static_cast<size_t>(surface.triangles.rows()));
  std::map<std::array<int, 3>, int> seen;
  for (Eigen::Index f = 0; f < surface.triangles.rows(); ++f) {
    std::array<int, 3> t;
    bool in_range = true;
    for (int k = 0; k < 3; ++k) {
      const int v = surface.triangles(f, k);
      in_range &= v >= 0 && v < nv;
      t[k] = in_range ? remap[v] : -1;
    }
    const bool collapsed = !in_range || t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (collapsed && (options.remove_degenerate || !in_range)) {
      ++rep.removed_degenerate;
      continue;
    }
    if (options.remove_duplicates && !collapsed) {
      std::array<int, 3> key = t;
      std::sort(key.begin(), key.end());
      if (!seen.emplace(key, 1).second) {
        ++rep.removed_duplicates;
        continue;
      }
    }
    tris.push_back(t);
  }

  if (options.fix_orientation && !tris.empty()) {
    // triangles across each edge used exactly twice
    std::map<std::pair<int, int>, std::vector<int>> edge_tris;
    for (size_t f = 0; f < tris.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = tris[f][k], b = tris[f][(k + 1) % 3];
        if (a != b) edge_tris[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
      }
    auto uses_forward = [&tris](int f, int a, int b) {  // does triangle f traverse a -> b?
      for (int k = 0; k < 3; ++k)
        if (tris[f][k] == a && tris[f][(k + 1) % 3] == b) return true;
      return false;
    };
    auto flip = [&tris](int f) { std::swap(tris[f][1], tris[f][2]); };
    std::vector<int> part(tris.size(), -1);
    int parts = 0;
    for (size_t seed = 0; seed < tris.size(); ++seed) {
      if (part[seed] >= 0) continue;
      // breadth-first over manifold edges: a neighbour must traverse the shared edge the other way
      std::vector<int> members;
      std::queue<int> todo;
      todo.push(static_cast<int>(seed));
      part[seed] = parts;
      bool closed = true;
      while (!todo.empty()) {
        const int f = todo.front();
        todo.pop();
        members.push_back(f);
        for (int k = 0; k < 3; ++k) {
          const int a = tris[f][k], b = tris[f][(k + 1) % 3];
          const auto& across = edge_tris[{std::min(a, b), std::max(a, b)}];
          if (across.size() != 2) {
            closed = false;
            continue;
          }
          const int g = across[0] == f ? across[1] : across[0];
          if (part[g] >= 0) continue;
          if (uses_forward(g, a, b)) {
            flip(g);
            ++rep.flipped_triangles;
          }
          part[g] = parts;
          todo.push(g);
        }
      }
      // a closed part with negative volume is inside out: turn it around
      if (closed) {
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int f : members) centre += V.row(tris[f][0]).transpose();
        centre /= static_cast<double>(members.size());
        double volume6 = 0;
        for (int f : members) {
          const Eigen::Vector3d a = V.row(tris[f][0]).transpose() - centre, b = V.row(tris[f][1]).transpose() - centre,
                                c = V.row(tris[f][2]).transpose() - centre;
          volume6 += a.dot(b.cross(c));
        }
        if (volume6 < 0) {
          for (int f : members) flip(f);
          rep.flipped_triangles += static_cast<int>(members.size());
        }
      }
      ++parts;
    }
    for (const auto& [edge, across] : edge_tris)
      if (across.size() == 2 && uses_forward(across[0], edge.first, edge.second) ==
                                    uses_forward(across[1], edge.first, edge.second))
        ++rep.unresolved_orientation;
  }

  // keep used vertices only, in their original order
  std::vector<int> index(static_cast<size_t>(nv), -1);
  for (const auto& t : tris)
    for (int v : t) index[v] = 0;
  int used = 0;
  for (int& i : index)
    if (i == 0) i = used++;
  rep.removed_unused_vertices = nv - used - rep.welded_vertices;
  if (rep.removed_unused_vertices < 0) rep.removed_unused_vertices = 0;

  SurfaceMesh out;
  out.vertices.resize(used, 3);
  for (int v = 0; v < nv; ++v)
    if (index[v] >= 0) out.vertices.row(index[v]) = V.row(v);
  out.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) out.triangles(static_cast<Eigen::Index>(f), k) = index[tris[f][k]];
  if (report_out != nullptr) *report_out = rep;
  return out;
}

std::string RepairReport::summary() const {
  if (!changed() && unresolved_orientation == 0) return "repair: nothing to repair\n";
  std::string s;
  auto line = [&s](int n, const char* what) {
    if (n > 0) s += "repair: " + std::to_string(n) + what + "\n";
  };
  line(welded_vertices, " duplicate vertices welded");
  line(removed_degenerate, " degenerate triangles removed");
  line(removed_duplicates, " duplicate triangles removed");
  line(flipped_triangles, " triangles flipped to a consistent, outward orientation");
  line(removed_unused_vertices, " unused vertices removed");
  if (unresolved_orientation > 0)
    s += "repair: " + std::to_string(unresolved_orientation) +
         " edges could not be oriented consistently (a one-sided part); fix it in your mesh tool\n";
  return s;
}

}  // namespace sinew

namespace sinew {

std::string needs_wrap(const SurfaceReport& r) {
  std::string s;
  auto add = [&s](int n, const char* what) {
    if (n <= 0) return;
    if (!s.empty()) s += ", ";
    s += std::to_string(n) + what;
  };
  add(r.self_intersections, r.self_intersections_capped ? "+ pairs of crossing triangles" : " pairs of crossing triangles");
  add(r.open_edges, " open edges (holes)");
  add(r.non_manifold_edges, " non-manifold edges");
  add(r.components > 1 ? r.components : 0, " separate parts");
  return s;
}

}  // namespace sinew
