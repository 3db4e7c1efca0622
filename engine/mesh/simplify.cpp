// Surface simplification by edge collapse with quadric error metrics (Garland and
// Heckbert 1997): each vertex carries the sum of its faces' plane quadrics, the edge
// whose collapse moves the surface least goes first. A collapse is refused when it
// would break the closed manifold (the link condition; a neighbour left with two
// faces) or turn a face over, so a clean closed solid stays one. Kept vertices (the
// extremes, those around a crossing) never move; vertices on the ground never move up.
#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"
#include "mesh/surface_query.hpp"

namespace sinew {
namespace {

using Quadric = Eigen::Matrix4d;

struct Candidate {
  double cost;
  int u, v;
  unsigned stamp_u, stamp_v;
  Eigen::Vector3d position;
  bool operator<(const Candidate& o) const { return cost > o.cost; }  // a min-heap
};

class Simplifier {
 public:
  // kept: vertices that never move (a collapse onto one takes its position); ground:
  // vertices on the lowest level, which never move up (a collapse onto one keeps its height)
  Simplifier(const SurfaceMesh& s, std::vector<char> kept, std::vector<char> ground)
      : kept_(std::move(kept)), ground_(std::move(ground)) {
    const int n = static_cast<int>(s.vertices.rows());
    lo_ = s.vertices.colwise().minCoeff().transpose();
    hi_ = s.vertices.colwise().maxCoeff().transpose();
    pos_.resize(n);
    for (int i = 0; i < n; ++i) pos_[i] = s.vertices.row(i).transpose();
    faces_.resize(s.triangles.rows());
    for (Eigen::Index f = 0; f < s.triangles.rows(); ++f)
      faces_[f] = {s.triangles(f, 0), s.triangles(f, 1), s.triangles(f, 2)};
    face_alive_.assign(faces_.size(), true);
    vertex_faces_.resize(n);
    for (size_t f = 0; f < faces_.size(); ++f)
      for (int v : faces_[f]) vertex_faces_[v].push_back(static_cast<int>(f));
    alive_.assign(n, true);
    stamp_.assign(n, 0);
    alive_count_ = n;
    // each vertex: the area-weighted quadrics of its faces' planes
    quadric_.assign(n, Quadric::Zero());
    for (size_t f = 0; f < faces_.size(); ++f) {
      const Eigen::Vector3d a = pos_[faces_[f][0]], b = pos_[faces_[f][1]], c = pos_[faces_[f][2]];
      Eigen::Vector3d nrm = (b - a).cross(c - a);
      const double area2 = nrm.norm();
      if (!(area2 > 0)) continue;
      nrm /= area2;
      const Eigen::Vector4d plane(nrm.x(), nrm.y(), nrm.z(), -nrm.dot(a));
      const Quadric q = 0.5 * area2 * plane * plane.transpose();
      for (int v : faces_[f]) quadric_[v] += q;
    }
    for (int u = 0; u < n; ++u)
      for (int v : neighbours(u))
        if (u < v) push(u, v);
  }

  int alive_vertices() const { return alive_count_; }

  // collapses edges, cheapest first, until `target` vertices are left or none can go
  void run(int target) {
    while (alive_count_ > target && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (!alive_[c.u] || !alive_[c.v] || stamp_[c.u] != c.stamp_u || stamp_[c.v] != c.stamp_v) continue;
      collapse(c.u, c.v, c.position);
    }
  }

  SurfaceMesh result() const {
    std::vector<int> index(pos_.size(), -1);
    int n = 0;
    for (size_t i = 0; i < pos_.size(); ++i)
      if (alive_[i]) index[i] = n++;
    SurfaceMesh out;
    out.vertices.resize(n, 3);
    for (size_t i = 0; i < pos_.size(); ++i)
      if (alive_[i]) out.vertices.row(index[i]) = pos_[i].transpose();
    int m = 0;
    for (size_t f = 0; f < faces_.size(); ++f) m += face_alive_[f];
    out.triangles.resize(m, 3);
    m = 0;
    for (size_t f = 0; f < faces_.size(); ++f)
      if (face_alive_[f]) {
        for (int k = 0; k < 3; ++k) out.triangles(m, k) = index[faces_[f][k]];
        ++m;
      }
    return out;
  }

 private:
  std::set<int> neighbours(int u) const {
    std::set<int> out;
    for (int f : vertex_faces_[u])
      for (int w : faces_[f])
        if (w != u) out.insert(w);
    return out;
  }

  double error(const Quadric& q, const Eigen::Vector3d& p) const {
    const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1.0);
    return std::max(0.0, h.dot(q * h));
  }

  void push(int u, int v) {
    const Quadric q = quadric_[u] + quadric_[v];
    const Eigen::Vector3d a = pos_[u], b = pos_[v];
    std::vector<Eigen::Vector3d> tries;
    if (kept_[u] && kept_[v]) return;  // neither may go
    if (kept_[u] || kept_[v]) {
      tries = {kept_[u] ? a : b};  // onto the kept one
    } else if (ground_[u] != ground_[v]) {
      tries = {ground_[u] ? a : b};  // onto the ground one: the contact stays where it was
    } else {
      // the best of the endpoints, the midpoint and (when it lies near the edge) the quadric's minimum
      tries = {a, b, 0.5 * (a + b)};
      const Eigen::Matrix3d A = q.topLeftCorner<3, 3>();
      Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
      if (lu.rank() == 3) {
        const Eigen::Vector3d opt = lu.solve(-q.topRightCorner<3, 1>());
        if (opt.allFinite() && (opt - 0.5 * (a + b)).norm() <= (a - b).norm()) tries.push_back(opt);
      }
      if (ground_[u])  // both on the ground: on it still, at the lower one's height
        for (auto& p : tries) p.y() = std::min(a.y(), b.y());
    }
    Candidate c{std::numeric_limits<double>::infinity(), u, v, stamp_[u], stamp_[v], a};
    // never out of the input's bounding box: not below its lowest level, not past its extremes
    for (auto& p : tries) p = p.cwiseMax(lo_).cwiseMin(hi_);
    for (const auto& p : tries)
      if (const double e = error(q, p); e < c.cost) c.cost = e, c.position = p;
    heap_.push(c);
  }

  Eigen::Vector3d normal(const std::array<int, 3>& f, int moved, const Eigen::Vector3d& to) const {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = f[k] == moved ? to : pos_[f[k]];
    return (p[1] - p[0]).cross(p[2] - p[0]);
  }

  // would a face around u or v, with v merged into u at p, fold back onto a face across one
  // of its edges (a fin: the two nearly opposite)? Such faces share vertices, so the crossing
  // test does not see them, but TetGen refuses the surface.
  bool folds(int u, int v, const Eigen::Vector3d& p, const std::vector<int>& shared) const {
    const auto renamed = [&](int f) {
      std::array<int, 3> t = faces_[f];
      for (int& w : t)
        if (w == v) w = u;
      return t;
    };
    const auto face_normal_after = [&](const std::array<int, 3>& t) {
      Eigen::Vector3d q[3];
      for (int k = 0; k < 3; ++k) q[k] = t[k] == u ? p : pos_[t[k]];
      return Eigen::Vector3d((q[1] - q[0]).cross(q[2] - q[0]));
    };
    const auto is_shared = [&](int f) { return std::find(shared.begin(), shared.end(), f) != shared.end(); };
    for (int m : {u, v})
      for (int f : vertex_faces_[m]) {
        if (is_shared(f)) continue;
        const std::array<int, 3> t = renamed(f);
        const Eigen::Vector3d nf = face_normal_after(t);
        for (int k = 0; k < 3; ++k) {
          const int a = t[k], b = t[(k + 1) % 3];
          // the other face over edge a-b (v's faces count as u's)
          for (int src : {a == u ? v : -1, a})
            if (src >= 0)
              for (int g : vertex_faces_[src]) {
                if (g == f || is_shared(g) || !face_alive_[g]) continue;
                const std::array<int, 3> tg = renamed(g);
                if (std::find(tg.begin(), tg.end(), a) == tg.end() || std::find(tg.begin(), tg.end(), b) == tg.end())
                  continue;
                const Eigen::Vector3d ng = face_normal_after(tg);
                if (nf.dot(ng) < -0.9 * nf.norm() * ng.norm()) return true;
              }
        }
      }
    return false;
  }

  bool collapse(int u, int v, const Eigen::Vector3d& p) {
    // the faces on the edge, and the vertices opposite it
    std::vector<int> shared, opposite;
    for (int f : vertex_faces_[u])
      if (std::find(faces_[f].begin(), faces_[f].end(), v) != faces_[f].end()) {
        shared.push_back(f);
        for (int w : faces_[f])
          if (w != u && w != v) opposite.push_back(w);
      }
    if (shared.size() != 2) return false;  // not a manifold edge
    // the link condition: u and v have no common neighbour but the two opposite vertices
    const std::set<int> nu = neighbours(u), nv = neighbours(v);
    int common = 0;
    for (int w : nu) common += nv.count(w) > 0;
    if (common != 2) return false;
    // an opposite vertex left on two faces would be a fold (a tetrahedron collapses flat)
    for (int w : opposite)
      if (vertex_faces_[w].size() <= 3) return false;
    // no face around u or v turns over or collapses
    for (int moved : {u, v})
      for (int f : vertex_faces_[moved]) {
        if (std::find(shared.begin(), shared.end(), f) != shared.end()) continue;
        const Eigen::Vector3d before = normal(faces_[f], moved, pos_[moved]), after = normal(faces_[f], moved, p);
        if (!(after.norm() > 1e-3 * before.norm()) || after.dot(before) < 0.2 * after.norm() * before.norm()) return false;
      }
    if (folds(u, v, p, shared)) return false;
    // collapse v into u at p
    for (int f : shared) face_alive_[f] = false;
    for (int w : opposite) {
      auto& fw = vertex_faces_[w];
      fw.erase(std::remove_if(fw.begin(), fw.end(), [&](int f) { return !face_alive_[f]; }), fw.end());
    }
    std::vector<int> merged;
    for (int f : vertex_faces_[u])
      if (face_alive_[f]) merged.push_back(f);
    for (int f : vertex_faces_[v])
      if (face_alive_[f]) {
        for (int& w : faces_[f])
          if (w == v) w = u;
        merged.push_back(f);
      }
    vertex_faces_[u] = std::move(merged);
    vertex_faces_[v].clear();
    alive_[v] = false;
    kept_[u] = kept_[u] || kept_[v];
    ground_[u] = ground_[u] || ground_[v];
    --alive_count_;
    pos_[u] = p;
    quadric_[u] += quadric_[v];
    ++stamp_[u];
    for (int w : neighbours(u)) {
      ++stamp_[w];  // its edges' costs changed with u's position
      for (int x : neighbours(w)) push(std::min(w, x), std::max(w, x));
    }
    return true;
  }

  std::vector<Eigen::Vector3d> pos_;
  std::vector<std::array<int, 3>> faces_;
  Eigen::Vector3d lo_, hi_;  // the input's bounding box
  std::vector<char> kept_, ground_;
  std::vector<bool> face_alive_, alive_;
  std::vector<std::vector<int>> vertex_faces_;
  std::vector<unsigned> stamp_;
  std::vector<Quadric> quadric_;
  std::priority_queue<Candidate> heap_;
  int alive_count_ = 0;
};

}  // namespace

namespace {

// the vertices that stay put: the extremes in x and z (the body's length)
std::vector<char> extreme_vertices(const SurfaceMesh& s) {
  std::vector<char> kept(static_cast<size_t>(s.vertices.rows()), 0);
  if (s.vertices.rows() == 0) return kept;
  for (int axis : {0, 2}) {
    Eigen::Index lo = 0, hi = 0;
    s.vertices.col(axis).minCoeff(&lo);
    s.vertices.col(axis).maxCoeff(&hi);
    kept[lo] = kept[hi] = 1;
  }
  return kept;
}

// the vertices on the surface's lowest level (within 0.1% of its size)
std::vector<char> lowest_vertices(const SurfaceMesh& s) {
  std::vector<char> ground(static_cast<size_t>(s.vertices.rows()), 0);
  if (s.vertices.rows() == 0) return ground;
  const double tol = 1e-3 * (s.vertices.colwise().maxCoeff() - s.vertices.colwise().minCoeff()).norm();
  const double lowest = s.vertices.col(1).minCoeff();
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) ground[i] = s.vertices(i, 1) <= lowest + tol;
  return ground;
}

}  // namespace

SurfaceMesh simplify_surface(const SurfaceMesh& surface, int max_vertices, SimplifyReport* report) {
  SimplifyReport rep;
  rep.vertices_before = static_cast<int>(surface.vertices.rows());
  rep.vertices_after = rep.vertices_before;
  const SurfaceReport check = analyze_surface(surface, SurfaceCheckOptions{false});
  if (rep.vertices_before <= max_vertices || !check.closed || check.degenerate_triangles > 0 ||
      check.inconsistent_edges > 0) {
    // nothing to do, or not a clean closed surface (the mesher says what is wrong with it)
    if (report) *report = rep;
    return surface;
  }
  std::vector<char> kept = extreme_vertices(surface);
  const std::vector<char> ground = lowest_vertices(surface);
  const int base_kept = static_cast<int>(std::count(kept.begin(), kept.end(), 1));
  SurfaceMesh out;
  // a crossing is undone by keeping the input's vertices around it, in a box around the
  // crossing triangles that grows each round, and simplifying again (four rounds at most)
  for (int round = 0; round < 4; ++round) {
    ++rep.rounds;
    Simplifier s(surface, kept, ground);
    s.run(std::max(max_vertices, 4));
    out = s.result();
    const SurfaceReport r = analyze_surface(out);
    rep.crossing = r.self_intersections > 0;
    if (r.self_intersections == 0) break;
    // the boxes around each crossing pair, grown by the pair's size (more each round)
    std::vector<Eigen::AlignedBox3d> boxes;
    for (const auto& pair : r.crossing_pairs) {
      Eigen::AlignedBox3d box;
      for (int t : pair)
        for (int k = 0; k < 3; ++k) box.extend(out.vertices.row(out.triangles(t, k)).transpose());
      const double grow = 0.5 * round * box.diagonal().norm();
      box.min().array() -= grow;
      box.max().array() += grow;
      boxes.push_back(box);
    }
    int added = 0;
    for (Eigen::Index v = 0; v < surface.vertices.rows(); ++v) {
      if (kept[v]) continue;
      const Eigen::Vector3d p = surface.vertices.row(v).transpose();
      for (const auto& box : boxes)
        if (box.contains(p)) {
          kept[v] = 1;
          ++added;
          break;
        }
    }
    if (added == 0) break;  // nothing more to keep: the crossing is the input's own
    // keeping this much would hardly simplify it: said as a crossing (the caller simplifies less)
    if (std::count(kept.begin(), kept.end(), 1) > std::max<Eigen::Index>(2 * max_vertices, surface.vertices.rows() / 10))
      break;
  }
  rep.kept_for_crossings = static_cast<int>(std::count(kept.begin(), kept.end(), 1)) - base_kept;
  rep.vertices_after = static_cast<int>(out.vertices.rows());
  if (report) *report = rep;
  return out;
}

namespace {

double min_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  auto angle = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    const Eigen::Vector3d u = q - p, v = r - p;
    const double nu = u.norm(), nv = v.norm();
    if (!(nu > 0 && nv > 0)) return 0.0;
    return std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

Eigen::Vector3d face_normal(const std::vector<Eigen::Vector3d>& pos, const std::array<int, 3>& f) {
  return (pos[f[1]] - pos[f[0]]).cross(pos[f[2]] - pos[f[0]]);
}

// flips edges whose two triangles get a larger smallest angle from the other diagonal,
// where the two triangles are nearly coplanar (so the shape does not change); true if any
bool flip_pass(const std::vector<Eigen::Vector3d>& pos, std::vector<std::array<int, 3>>& faces) {
  const double coplanar = std::cos(20.0 * 3.14159265358979323846 / 180.0);
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  std::vector<int> valence(pos.size(), 0);
  auto build = [&] {
    edge_faces.clear();
    std::fill(valence.begin(), valence.end(), 0);
    for (size_t f = 0; f < faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int u = faces[f][k], v = faces[f][(k + 1) % 3];
        edge_faces[{std::min(u, v), std::max(u, v)}].push_back(static_cast<int>(f));
        if (u < v) ++valence[u], ++valence[v];
      }
    // each edge is counted once from its u < v side, and every closed edge has both sides
  };
  build();
  std::vector<char> touched(faces.size(), 0);
  bool any = false;
  for (const auto& [edge, fs] : edge_faces) {
    if (fs.size() != 2 || touched[fs[0]] || touched[fs[1]]) continue;
    const int u = edge.first, v = edge.second;
    auto other = [&](const std::array<int, 3>& f) {
      for (int w : f)
        if (w != u && w != v) return w;
      return -1;
    };
    // orient: f1 runs u -> v, f2 runs v -> u
    int f1 = fs[0], f2 = fs[1];
    auto runs = [&](const std::array<int, 3>& f, int from, int to) {
      for (int k = 0; k < 3; ++k)
        if (f[k] == from && f[(k + 1) % 3] == to) return true;
      return false;
    };
    if (!runs(faces[f1], u, v)) std::swap(f1, f2);
    if (!runs(faces[f1], u, v) || !runs(faces[f2], v, u)) continue;
    const int a = other(faces[f1]), b = other(faces[f2]);
    if (a < 0 || b < 0 || a == b || edge_faces.count({std::min(a, b), std::max(a, b)})) continue;
    if (valence[u] <= 3 || valence[v] <= 3) continue;  // a vertex of valence 3 would be left with 2 faces
    const Eigen::Vector3d n1 = face_normal(pos, faces[f1]), n2 = face_normal(pos, faces[f2]);
    if (n1.dot(n2) < coplanar * n1.norm() * n2.norm()) continue;  // a crease: keep it
    const std::array<int, 3> g1 = {u, b, a}, g2 = {b, v, a};
    const Eigen::Vector3d m1 = face_normal(pos, g1), m2 = face_normal(pos, g2);
    if (m1.dot(m2) < coplanar * m1.norm() * m2.norm() || m1.dot(n1 + n2) <= 0 || m2.dot(n1 + n2) <= 0) continue;
    const double before = std::min(min_angle(pos[u], pos[v], pos[a]), min_angle(pos[v], pos[u], pos[b]));
    const double after = std::min(min_angle(pos[u], pos[b], pos[a]), min_angle(pos[b], pos[v], pos[a]));
    if (after <= before + 1e-3) continue;
    faces[f1] = g1;
    faces[f2] = g2;
    touched[f1] = touched[f2] = 1;  // their edges changed: look at them again next pass
    --valence[u], --valence[v], ++valence[a], ++valence[b];
    any = true;
  }
  return any;
}

}  // namespace

SurfaceMesh relax_surface(const SurfaceMesh& surface, const SurfaceMesh& reference, int iterations) {
  const SurfaceReport check = analyze_surface(surface, SurfaceCheckOptions{false});
  if (!check.closed || check.degenerate_triangles > 0 || check.inconsistent_edges > 0 || iterations <= 0) return surface;
  const int n = static_cast<int>(surface.vertices.rows());
  std::vector<Eigen::Vector3d> pos(n);
  for (int i = 0; i < n; ++i) pos[i] = surface.vertices.row(i).transpose();
  std::vector<std::array<int, 3>> faces(surface.triangles.rows());
  for (Eigen::Index f = 0; f < surface.triangles.rows(); ++f)
    faces[f] = {surface.triangles(f, 0), surface.triangles(f, 1), surface.triangles(f, 2)};
  // what placement gave it stays: the extremes do not move, the lowest level does not rise
  const std::vector<char> extreme = extreme_vertices(surface), ground = lowest_vertices(surface);
  const double flat = 1e-9 * (surface.vertices.colwise().maxCoeff() - surface.vertices.colwise().minCoeff()).norm();
  for (int it = 0; it < iterations; ++it) {
    for (int k = 0; k < 3 && flip_pass(pos, faces); ++k) {
    }
    // tangential smoothing towards the neighbours' centroid, then back onto the reference surface
    std::vector<std::vector<int>> vertex_faces(n);
    std::vector<std::set<int>> neighbours(n);
    for (size_t f = 0; f < faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        vertex_faces[faces[f][k]].push_back(static_cast<int>(f));
        neighbours[faces[f][k]].insert(faces[f][(k + 1) % 3]);
        neighbours[faces[f][k]].insert(faces[f][(k + 2) % 3]);
      }
    for (int v = 0; v < n; ++v) {
      if (neighbours[v].empty() || extreme[v]) continue;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
      for (int w : neighbours[v]) centroid += pos[w];
      centroid /= static_cast<double>(neighbours[v].size());
      for (int f : vertex_faces[v]) normal += face_normal(pos, faces[f]);
      if (!(normal.norm() > 0)) continue;
      normal.normalize();
      Eigen::Vector3d d = centroid - pos[v];
      d -= normal * normal.dot(d);
      const Eigen::Vector3d moved =
          closest_surface_point(reference.vertices, reference.triangles, pos[v] + 0.5 * d).position;
      if (ground[v] && moved.y() > pos[v].y() + flat) continue;
      // refused if a face around it would turn over or collapse
      bool ok = true;
      const Eigen::Vector3d old = pos[v];
      std::vector<Eigen::Vector3d> before;
      for (int f : vertex_faces[v]) before.push_back(face_normal(pos, faces[f]));
      pos[v] = moved;
      for (size_t i = 0; i < vertex_faces[v].size() && ok; ++i) {
        const Eigen::Vector3d after = face_normal(pos, faces[vertex_faces[v][i]]);
        ok = after.norm() > 1e-3 * before[i].norm() && after.dot(before[i]) > 0.5 * after.norm() * before[i].norm();
      }
      if (!ok) pos[v] = old;
    }
  }
  SurfaceMesh out;
  out.vertices.resize(n, 3);
  for (int i = 0; i < n; ++i) out.vertices.row(i) = pos[i].transpose();
  out.triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) out.triangles(static_cast<Eigen::Index>(f), k) = faces[f][k];
  // whatever went wrong (a fold the local checks missed) leaves the surface as it was
  const SurfaceReport after = analyze_surface(out);
  if (!after.closed || after.degenerate_triangles > 0 || after.inconsistent_edges > 0 || after.non_manifold_edges > 0 ||
      after.self_intersections > 0)
    return surface;
  return out;
}

}  // namespace sinew
