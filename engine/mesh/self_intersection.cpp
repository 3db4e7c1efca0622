// Self-intersection search: triangles are binned into a uniform grid by their bounding
// boxes, each candidate pair is tested once (in the cell holding the low corner of the
// two boxes' overlap), and the exact test (triangles_intersect, CGAL's exact predicates,
// in wrap.cpp) runs within a fixed budget of pairs.
#include "mesh/self_intersection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace sinew::detail {

using Vec3 = Eigen::Vector3d;

void find_self_intersections(const SurfaceMesh& surface, const SurfaceCheckOptions& options, SurfaceReport& r) {
  const auto& V = surface.vertices;
  const auto& F = surface.triangles;
  r.self_intersections = 0;
  r.self_intersections_capped = false;
  r.self_intersections_checked = false;
  r.crossing_pairs.clear();
  const Eigen::Index nf = F.rows();
  if (nf < 2 || !V.allFinite()) {
    r.self_intersections_checked = nf < 2;
    return;
  }
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows()) return;  // broken indices: reported as degenerate

  // cubic cells, about 2 cbrt(#F) along the longest side: at most ~8 #F cells in all, so
  // flat or thin surfaces cannot blow the grid up
  const Vec3 lo = V.colwise().minCoeff().transpose(), hi = V.colwise().maxCoeff().transpose();
  const Vec3 ext = (hi - lo).cwiseMax(1e-300);
  // (small surfaces: one cell, every pair once)
  const int resolution =
      nf <= 64 ? 1 : std::clamp(static_cast<int>(std::ceil(2.0 * std::cbrt(static_cast<double>(nf)))), 1, 1024);
  const double cell = ext.maxCoeff() / resolution;
  Eigen::Vector3i dims;
  for (int k = 0; k < 3; ++k) dims(k) = std::clamp(static_cast<int>(std::ceil(ext(k) / cell)), 1, resolution);
  auto cell_of = [&](const Vec3& p, Eigen::Vector3i& c) {
    for (int k = 0; k < 3; ++k)
      c(k) = std::clamp(static_cast<int>(std::floor((p(k) - lo(k)) / ext(k) * dims(k))), 0, dims(k) - 1);
  };
  std::vector<Eigen::AlignedBox3d> box(static_cast<size_t>(nf));
  std::vector<std::pair<int64_t, int>> entries;  // (cell id, triangle)
  entries.reserve(static_cast<size_t>(nf) * 2);
  const long long budget = options.max_pair_tests;
  const long long max_entries = 64 * static_cast<long long>(nf) + 4096;
  for (Eigen::Index f = 0; f < nf; ++f) {
    Eigen::AlignedBox3d b;
    for (int k = 0; k < 3; ++k) b.extend(V.row(F(f, k)).transpose());
    box[static_cast<size_t>(f)] = b;
    Eigen::Vector3i c0, c1;
    cell_of(b.min(), c0);
    cell_of(b.max(), c1);
    // memory is bounded too: giant triangles over most of the grid leave the check incomplete
    const long long cells = static_cast<long long>(c1.x() - c0.x() + 1) * (c1.y() - c0.y() + 1) * (c1.z() - c0.z() + 1);
    if (static_cast<long long>(entries.size()) + cells > max_entries) return;
    for (int x = c0.x(); x <= c1.x(); ++x)
      for (int y = c0.y(); y <= c1.y(); ++y)
        for (int z = c0.z(); z <= c1.z(); ++z)
          entries.push_back({(static_cast<int64_t>(x) * dims.y() + y) * dims.z() + z, static_cast<int>(f)});
  }
  std::sort(entries.begin(), entries.end());

  long long tests = 0, candidates = 0;
  for (size_t i = 0; i < entries.size();) {
    size_t j = i;
    while (j < entries.size() && entries[j].first == entries[i].first) ++j;
    const int64_t id = entries[i].first;
    const Eigen::Vector3i here(static_cast<int>(id / (static_cast<int64_t>(dims.y()) * dims.z())),
                               static_cast<int>((id / dims.z()) % dims.y()), static_cast<int>(id % dims.z()));
    for (size_t a = i; a < j; ++a) {
      for (size_t b = a + 1; b < j; ++b) {
        const int fa = entries[a].second, fb = entries[b].second;
        const auto& ba = box[static_cast<size_t>(fa)];
        const auto& bb = box[static_cast<size_t>(fb)];
        // candidates count against the budget too: big triangles share many cells
        if (++candidates > 8 * budget) return;
        if (!ba.intersects(bb)) continue;
        // test each pair once: in the cell of the low corner of the boxes' overlap
        Eigen::Vector3i owner;
        cell_of(ba.min().cwiseMax(bb.min()), owner);
        if (owner != here) continue;
        // neighbours (sharing a vertex) are left out: their contact is the mesh's connectivity
        bool shared = false;
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) shared |= F(fa, p) == F(fb, q);
        if (shared) continue;
        if (++tests > budget) return;  // incomplete: self_intersections_checked stays false
        const bool hit = triangles_intersect(V.row(F(fa, 0)).transpose(), V.row(F(fa, 1)).transpose(),
                                             V.row(F(fa, 2)).transpose(), V.row(F(fb, 0)).transpose(),
                                             V.row(F(fb, 1)).transpose(), V.row(F(fb, 2)).transpose());
        if (!hit) continue;
        r.crossing_pairs.push_back({std::min(fa, fb), std::max(fa, fb)});
        if (r.self_intersections == 0) {
          r.first_intersection[0] = std::min(fa, fb);
          r.first_intersection[1] = std::max(fa, fb);
        }
        if (++r.self_intersections >= options.max_intersections) {
          r.self_intersections_capped = true;
          r.self_intersections_checked = true;
          return;
        }
      }
    }
    i = j;
  }
  r.self_intersections_checked = true;
}

}  // namespace sinew::detail
