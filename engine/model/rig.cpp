#include "model/rig.hpp"

#include <algorithm>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "mesh/mesh_io.hpp"
#include "mesh/surface_query.hpp"
#include "model/compile.hpp"
#include "model/feet.hpp"
#include "spec/motor_defaults.hpp"

namespace sinew {
namespace {

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[1024];
  va_list a;
  va_start(a, f);
  std::vsnprintf(buf, sizeof buf, f, a);
  va_end(a);
  return buf;
}

constexpr int kLevels = 240;        // horizontal slices of the body's height
constexpr double kWiden = 1.8;      // a slice this many times wider than a little lower: the leg has ended

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
};

// the slice of one foot's part of the body at one height
struct Slice {
  bool empty = true;
  double min_x = 0, max_x = 0, min_z = 0, max_z = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // xz of the cut edges' points
  double width_x() const { return max_x - min_x; }
  double width_z() const { return max_z - min_z; }
};

struct Sweep {
  std::vector<double> heights;               // the levels
  std::vector<std::vector<Slice>> slices;    // [foot][level], up to where it ended
  std::vector<int> end_level;                // the last level that was still the leg (-1: none)
  std::vector<std::string> end_reason;       // "joins ..." / "widens ..." / "reaches the top"
};

// sweeps planes y = h upwards: each foot's part of the body below h (nodes joined by tet
// edges), until it joins another foot's part, widens abruptly or runs out
Sweep sweep_legs(const TetMesh& mesh, const std::vector<Foot>& feet, double y_min, double height, double tol) {
  const int n = static_cast<int>(mesh.nodes.rows()), nf = static_cast<int>(feet.size());
  std::vector<std::vector<int>> adj(n);
  for (int t = 0; t < mesh.tets.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        adj[mesh.tets(t, a)].push_back(mesh.tets(t, b));
        adj[mesh.tets(t, b)].push_back(mesh.tets(t, a));
      }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return mesh.nodes(a, 1) < mesh.nodes(b, 1); });
  UnionFind uf(n);
  std::vector<char> added(n, 0);
  std::vector<int> foot_of_node(n, -1);
  for (int f = 0; f < nf; ++f)
    for (int i : feet[f].nodes) foot_of_node[i] = f;

  Sweep s;
  s.slices.assign(nf, {});
  s.end_level.assign(nf, -1);
  s.end_reason.assign(nf, "");
  std::vector<char> active(nf, 1);
  const double dh = height / kLevels;
  // a widening is judged against the slice this far below (so a rounded sole, whose
  // slices grow like sqrt(h), is not taken for a hip), and only from that height up
  const int lag = std::max(3, static_cast<int>(std::ceil(0.05 * kLevels)));
  const double slack = std::max(1e-3, 0.02 * height);  // widths within this are equal (mesh resolution)
  // a foot that meshing lifted starts its window at its own sole
  std::vector<int> start(nf, 0);
  for (int f = 0; f < nf; ++f) start[f] = static_cast<int>(std::floor((feet[f].lowest - y_min) / dh));
  size_t next = 0;
  std::vector<int> root_foot(n, -1);
  for (int k = 0; k < kLevels; ++k) {
    const double h = y_min + std::max(tol, (k + 1) * dh) - (k + 1 == kLevels ? 1e-9 * height : 0.0);
    s.heights.push_back(h);
    while (next < order.size() && mesh.nodes(order[next], 1) <= h) {
      const int i = order[next++];
      added[i] = 1;
      for (int j : adj[i])
        if (added[j]) uf.parent[uf.find(i)] = uf.find(j);
    }
    // which feet each part holds
    std::map<int, std::vector<int>> feet_of_root;
    for (int f = 0; f < nf; ++f) feet_of_root[uf.find(feet[f].nodes.front())].push_back(f);
    std::fill(root_foot.begin(), root_foot.end(), -1);
    for (const auto& [r, fs] : feet_of_root) {
      if (fs.size() == 1) {
        root_foot[r] = fs.front();
        continue;
      }
      for (int f : fs)
        if (active[f]) {
          active[f] = 0;
          s.end_level[f] = k - 1;
          s.end_reason[f] = fmt("joins %zu other feet's part of the body at %.1f mm", fs.size() - 1, 1e3 * (h - y_min));
        }
    }
    // the slices of the active feet's parts
    std::vector<Slice> cut(nf);
    std::vector<int> count(nf, 0);
    for (int t = 0; t < mesh.tets.rows(); ++t) {
      int below = -1;
      bool above = false;
      for (int a = 0; a < 4; ++a) {
        if (mesh.nodes(mesh.tets(t, a), 1) <= h) below = mesh.tets(t, a);
        else above = true;
      }
      if (below < 0 || !above) continue;
      const int f = root_foot[uf.find(below)];
      if (f < 0 || !active[f]) continue;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const int i = mesh.tets(t, a), j = mesh.tets(t, b);
          const double yi = mesh.nodes(i, 1), yj = mesh.nodes(j, 1);
          if (!(yi <= h && yj > h)) continue;
          const double w = (h - yi) / (yj - yi);
          const double x = mesh.nodes(i, 0) + w * (mesh.nodes(j, 0) - mesh.nodes(i, 0));
          const double z = mesh.nodes(i, 2) + w * (mesh.nodes(j, 2) - mesh.nodes(i, 2));
          Slice& c = cut[f];
          if (c.empty) {
            c.empty = false;
            c.min_x = c.max_x = x;
            c.min_z = c.max_z = z;
          }
          c.min_x = std::min(c.min_x, x), c.max_x = std::max(c.max_x, x);
          c.min_z = std::min(c.min_z, z), c.max_z = std::max(c.max_z, z);
          c.centroid += Eigen::Vector2d(x, z);
          ++count[f];
        }
    }
    for (int f = 0; f < nf; ++f) {
      if (!active[f]) continue;
      Slice& c = cut[f];
      if (c.empty) {
        active[f] = 0;
        s.end_level[f] = k - 1;
        s.end_reason[f] = "reaches the top of the body";
        continue;
      }
      c.centroid /= count[f];
      std::vector<Slice>& hist = s.slices[f];
      hist.push_back(c);
      const int m = static_cast<int>(hist.size()) - 1;
      if (m >= start[f] + 2 * lag) {
        const Slice& low = hist[m - lag];
        if (c.width_x() > kWiden * low.width_x() + slack || c.width_z() > kWiden * low.width_z() + slack) {
          // the first level of the window that widened
          int j = m - lag + 1;
          while (j < m && !(hist[j].width_x() > kWiden * low.width_x() + slack ||
                            hist[j].width_z() > kWiden * low.width_z() + slack))
            ++j;
          active[f] = 0;
          s.end_level[f] = j - 1;
          hist.resize(j);
          s.end_reason[f] = fmt("widens into the body at %.1f mm (%.0f x %.0f mm to %.0f x %.0f mm)",
                                1e3 * (s.heights[j] - y_min), 1e3 * low.width_x(), 1e3 * low.width_z(),
                                1e3 * c.width_x(), 1e3 * c.width_z());
        }
      }
    }
  }
  for (int f = 0; f < nf; ++f)
    if (active[f]) {
      s.end_level[f] = static_cast<int>(s.slices[f].size()) - 1;
      s.end_reason[f] = "reaches the top of the body";
    }
  return s;
}

double polyline_length(const std::vector<Eigen::Vector3d>& p) {
  double L = 0;
  for (size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
  return L;
}

std::string unique_name(std::string base, const std::set<std::string>& taken) {
  if (!taken.count(base)) return base;
  for (int i = 2;; ++i) {
    const std::string s = base + "_" + std::to_string(i);
    if (!taken.count(s)) return s;
  }
}

// the fraction of surface nodes whose mirror image across z = zc lies on the surface (within tol)
double mirror_fraction(const TetMesh& mesh, const RowMatrixX3i& surface, double zc, double tol) {
  std::vector<char> on(mesh.nodes.rows(), 0);
  for (int f = 0; f < surface.rows(); ++f)
    for (int k = 0; k < 3; ++k) on[surface(f, k)] = 1;
  std::vector<int> nodes;
  for (int i = 0; i < mesh.nodes.rows(); ++i)
    if (on[i]) nodes.push_back(i);
  // at most about 300 of them, evenly through the list (each query visits every triangle)
  const size_t stride = std::max<size_t>(1, nodes.size() / 300);
  int n = 0, good = 0;
  for (size_t s = 0; s < nodes.size(); s += stride) {
    const int i = nodes[s];
    ++n;
    const Eigen::Vector3d p(mesh.nodes(i, 0), mesh.nodes(i, 1), 2 * zc - mesh.nodes(i, 2));
    if (closest_surface_point(mesh.nodes, surface, p).distance <= tol) ++good;
  }
  return n ? static_cast<double>(good) / n : 0.0;
}

}  // namespace

std::string RigResult::summary() const {
  std::string s = fmt("%zu foot contact patch%s at rest (a node within %.1f mm of the ground is on it)\n", feet.size(),
                      feet.size() == 1 ? "" : "es", 1e3 * foot_tolerance);
  if (lowest > foot_tolerance)
    s += fmt("(the body's lowest point is %.1f mm above the ground: heights are measured from it, as it settles there)\n",
             1e3 * lowest);
  for (size_t f = 0; f < feet.size(); ++f) {
    const RigFoot& ft = feet[f];
    s += fmt("  foot %zu at (%.1f, %.1f) mm, %.0f mm^2", f, 1e3 * ft.centroid.x(), 1e3 * ft.centroid.z(), 1e6 * ft.area);
    if (ft.lifted > 0) s += fmt(" (%.1f mm up: it touches once the body settles)", 1e3 * ft.lifted);
    s += ": ";
    if (ft.leg >= 0) s += fmt("leg %s, %.1f mm tall\n", legs[ft.leg].name.c_str(), 1e3 * legs[ft.leg].hip_height);
    else s += "no leg: " + ft.why_no_leg + "\n";
  }
  const int cables = static_cast<int>(spec.cables.size()) - first_new_cable;
  const int motors = static_cast<int>(spec.motors.size()) - first_new_motor;
  if (along_length) {
    s += fmt("no legs: %d cable%s along the body's left (+z) and right (-z) sides, a third of its height up\n", cables,
             cables == 1 ? "" : "s");
  } else {
    s += fmt("%zu leg%s:\n", legs.size(), legs.size() == 1 ? "" : "s");
    for (const RigLeg& l : legs) {
      s += fmt("  %-16s hip at %.1f mm, %.0f x %.0f mm, cables", l.name.c_str(), 1e3 * l.hip_height, 1e3 * l.width_x,
               1e3 * l.width_z);
      for (int c : l.cables) s += " " + spec.cables[c].name;
      if (l.mirror_leg >= 0) s += ", mirrors " + legs[l.mirror_leg].name;
      s += "\n";
    }
  }
  int mirrored = 0;
  for (size_t m = first_new_motor; m < spec.motors.size(); ++m) mirrored += spec.motors[m].mirror >= 0;
  s += fmt("%d cable%s, %d motor%s (%d with a mirror partner; the body is %sleft-right symmetric)\n", cables,
           cables == 1 ? "" : "s", motors, motors == 1 ? "" : "s", mirrored, symmetric ? "" : "not ");
  return s;
}

Result<RigResult> suggest_cables(const RobotSpec& input, const TetMesh& mesh, const RigOptions& options) {
  if (options.cables_per_leg != 1 && options.cables_per_leg != 2)
    return Error::invalid(fmt("cables per leg: expected 1 or 2, got %d", options.cables_per_leg));
  const int npts = std::max(2, options.points_per_cable);
  const int n = static_cast<int>(mesh.nodes.rows());
  if (n < 4 || mesh.tets.rows() < 1) return Error::invalid("the body has no tet mesh to rig");
  const RowMatrixX3i surface = boundary_triangles(mesh);
  Eigen::VectorXd X(3 * n);
  for (int i = 0; i < n; ++i) X.segment<3>(3 * i) = mesh.nodes.row(i).transpose();
  const Eigen::Vector3d lo = mesh.nodes.colwise().minCoeff().transpose(), hi = mesh.nodes.colwise().maxCoeff().transpose();
  const Eigen::Vector3d extent = hi - lo;
  const double H = extent.y(), L = extent.x(), W = extent.z();
  const double zc = 0.5 * (lo.z() + hi.z());

  RigResult r;
  r.foot_tolerance = rest_foot_tolerance(H);
  // a body a little off the ground (meshing lifts feet by a millimetre or two) drops onto
  // its lowest point when it settles: the feet are measured from there
  const double drop_allowance = std::max(5e-3, 0.05 * H);
  if (lo.y() > r.foot_tolerance && lo.y() > drop_allowance)
    return Error::invalid(fmt("no part of the body touches the ground at rest: its lowest point is %.1f mm above it "
                              "(feet are the surface within %.1f mm of y = 0); put it on the ground (mesh --on-ground, "
                              "or the editor's Body panel) and rig it again",
                              1e3 * lo.y(), 1e3 * r.foot_tolerance));
  if (lo.y() < -r.foot_tolerance)
    return Error::invalid(fmt("the body's lowest point is %.1f mm below the ground (y = 0): put it on the ground "
                              "(mesh --on-ground, or the editor's Body panel) and rig it again", -1e3 * lo.y()));
  r.lowest = lo.y();
  Eigen::VectorXd Xg = X;  // heights above the lowest point
  for (int i = 0; i < n; ++i) Xg[3 * i + 1] -= lo.y();
  // feet that meshing lifted a little (up to 5% of the height) still stand once it settles
  r.lifted_tolerance = lifted_foot_tolerance(H);
  std::vector<Foot> feet = rest_feet(surface, Xg);  // within r.foot_tolerance, then the lifted ones
  for (Foot& f : feet)
    if (f.lowest > r.foot_tolerance) f.centroid.y() += lo.y();
  for (Foot& f : feet) f.lowest += lo.y();
  for (const Foot& f : feet) {
    RigFoot rf;
    rf.centroid = f.centroid;
    rf.area = f.area;
    rf.nodes = static_cast<int>(f.nodes.size());
    rf.lifted = f.lowest - lo.y() > r.foot_tolerance ? f.lowest - lo.y() : 0.0;
    r.feet.push_back(rf);
  }

  // ---------------------------------------------------------------- the legs
  const Sweep sw = sweep_legs(mesh, feet, lo.y(), H, r.lifted_tolerance);
  const double min_leg = std::max(3e-3, 0.12 * H);
  for (size_t f = 0; f < feet.size(); ++f) {
    RigFoot& rf = r.feet[f];
    const int top = sw.end_level[f];
    rf.leg_top = top >= 0 ? sw.heights[top] : 0.0;
    if (sw.end_reason[f] == "reaches the top of the body") {
      rf.why_no_leg = fmt("its part of the body %s without a hip (%.1f mm): it is the body, not a leg",
                          sw.end_reason[f].c_str(), 1e3 * rf.leg_top);
      continue;
    }
    if (rf.leg_top < min_leg) {
      rf.why_no_leg = fmt("it %s: shorter than the %.1f mm a leg needs", sw.end_reason[f].c_str(), 1e3 * min_leg);
      continue;
    }
    RigLeg leg;
    leg.foot = static_cast<int>(f);
    leg.foot_centroid = feet[f].centroid;
    leg.hip_height = rf.leg_top;
    const Slice& mid = sw.slices[f][sw.slices[f].size() / 2];
    leg.width_x = mid.width_x();
    leg.width_z = mid.width_z();
    rf.leg = static_cast<int>(r.legs.size());
    r.legs.push_back(leg);
  }

  RobotSpec& spec = r.spec;
  spec = input;
  if (!options.keep_existing) {
    spec.cables.clear();
    spec.motors.clear();
  }
  r.first_new_cable = static_cast<int>(spec.cables.size());
  r.first_new_motor = static_cast<int>(spec.motors.size());
  std::set<std::string> cable_names, motor_names;
  for (const CableSpec& c : spec.cables) cable_names.insert(c.name);
  for (const MotorSpec& m : spec.motors) motor_names.insert(m.name);
  const double sym_tol = std::max(1e-3, 0.03 * std::max({L, W, H}));
  // (a simplified surface cuts corners by a few millimetres: most of it, not all, must mirror)
  r.symmetric = mirror_fraction(mesh, surface, zc, sym_tol) >= 0.9;

  // one cable and its motor; returns the motor's index
  auto add_cable = [&](const std::string& base, const std::vector<Eigen::Vector3d>& wanted) {
    std::vector<Eigen::Vector3d> pts;
    for (const Eigen::Vector3d& p : wanted) {
      const Eigen::Vector3d q = closest_surface_point(mesh.nodes, surface, p).position;
      if (pts.empty() || (q - pts.back()).norm() > 1e-6) pts.push_back(q);
    }
    if (pts.size() < 2) pts.push_back(pts.back() + Eigen::Vector3d(0, -1e-4, 0));  // never: the heights differ
    CableSpec c;
    c.name = unique_name(base, cable_names);
    cable_names.insert(c.name);
    for (const Eigen::Vector3d& p : pts) c.points.push_back(cable_point_at(p.x(), p.y(), p.z()));
    spec.cables.push_back(c);
    MotorSpec m;
    m.name = unique_name(base, motor_names);
    motor_names.insert(m.name);
    m.cables = {static_cast<int>(spec.cables.size()) - 1};
    const ContractionBounds b = contraction_bounds_for_cable(polyline_length(pts));
    m.min_contraction = b.min;
    m.max_contraction = b.max;
    spec.motors.push_back(m);
    return static_cast<int>(spec.motors.size()) - 1;
  };
  auto pair_motors = [&](int a, int b) {
    spec.motors[a].mirror = b;
    spec.motors[b].mirror = a;
  };

  if (!r.legs.empty()) {
    // names from each leg's place: front / middle / hind thirds of the length, left (+z) / right (-z)
    std::vector<int> order(r.legs.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Eigen::Vector3d &pa = r.legs[a].foot_centroid, &pb = r.legs[b].foot_centroid;
      if (std::abs(pa.x() - pb.x()) > 0.05 * L) return pa.x() > pb.x();  // left before right at about the same x
      return pa.z() > pb.z();
    });
    {
      std::vector<RigLeg> sorted;
      for (int i : order) sorted.push_back(r.legs[i]);
      r.legs = sorted;
      for (size_t l = 0; l < r.legs.size(); ++l) r.feet[r.legs[l].foot].leg = static_cast<int>(l);
    }
    std::set<std::string> leg_names;
    for (RigLeg& leg : r.legs) {
      const double fx = L > 0 ? (leg.foot_centroid.x() - lo.x()) / L : 0.5;
      const double dz = leg.foot_centroid.z() - zc;
      const std::string xw = fx > 2.0 / 3 ? "front" : fx < 1.0 / 3 ? "hind" : "middle";
      const std::string zw = dz > 0.1 * W ? "left" : dz < -0.1 * W ? "right" : "";
      leg.name = unique_name(zw.empty() ? xw : xw + "_" + zw, leg_names);
      leg_names.insert(leg.name);
    }
    // mirror partners: a left leg and the right leg at about the same x, mirrored in z
    if (r.symmetric) {
      const double pair_tol = std::max(2e-3, 0.05 * std::max(L, W));
      auto cost = [&](const RigLeg& a, const RigLeg& b) {
        return std::abs(a.foot_centroid.x() - b.foot_centroid.x()) +
               std::abs((a.foot_centroid.z() - zc) + (b.foot_centroid.z() - zc));
      };
      auto best = [&](size_t a) {
        int arg = -1;
        double c = pair_tol;
        for (size_t b = 0; b < r.legs.size(); ++b) {
          if (b == a) continue;
          const double za = r.legs[a].foot_centroid.z() - zc, zb = r.legs[b].foot_centroid.z() - zc;
          if (za * zb >= 0 || std::abs(za) < 0.1 * W) continue;  // opposite sides, off the middle
          const double k = cost(r.legs[a], r.legs[b]);
          if (k < c) c = k, arg = static_cast<int>(b);
        }
        return arg;
      };
      for (size_t a = 0; a < r.legs.size(); ++a) {
        const int b = best(a);
        if (b >= 0 && best(static_cast<size_t>(b)) == static_cast<int>(a)) r.legs[a].mirror_leg = b;
      }
    }
    // the cables: points from the hip down to just above the foot, on the front (max x)
    // and back (min x) of the leg's slices, in the middle of the slice across (z)
    for (RigLeg& leg : r.legs) {
      const std::vector<Slice>& sl = sw.slices[leg.foot];
      const int top = static_cast<int>(sl.size()) - 1;
      const double y_top = sw.heights[top];
      double y_bot = std::max(3.0 * r.foot_tolerance, 0.12 * y_top);
      {
        // on the leg itself, above a foot that is wider than the leg (a biped's sole)
        const Slice& mid = sl[sl.size() / 2];
        const double slack = std::max(1e-3, 0.02 * H);
        for (int k = 0; k < top / 2; ++k) {
          if (sw.heights[k] < y_bot) continue;
          if (sl[k].width_x() <= 1.5 * mid.width_x() + slack && sl[k].width_z() <= 1.5 * mid.width_z() + slack) break;
          y_bot = sw.heights[k + 1];
        }
      }
      auto level_at = [&](double y) {
        int best = 0;
        for (int k = 0; k <= top; ++k)
          if (std::abs(sw.heights[k] - y) < std::abs(sw.heights[best] - y)) best = k;
        return best;
      };
      std::vector<int> faces;
      if (options.cables_per_leg == 2) faces = {+1, -1};
      else faces = {-1};
      for (int face : faces) {
        std::vector<Eigen::Vector3d> wanted;
        for (int i = 0; i < npts; ++i) {
          const double y = y_top - (y_top - y_bot) * i / (npts - 1.0);
          const int k = level_at(y);
          const Slice& s = sl[k];
          wanted.emplace_back(face > 0 ? s.max_x : s.min_x, sw.heights[k], 0.5 * (s.min_z + s.max_z));
        }
        const int m = add_cable(leg.name + (face > 0 ? "_fwd" : "_bwd"), wanted);
        leg.cables.push_back(static_cast<int>(spec.motors[m].cables.front()));
        leg.motors.push_back(m);
      }
    }
    for (size_t a = 0; a < r.legs.size(); ++a) {
      const int b = r.legs[a].mirror_leg;
      if (b < static_cast<int>(a)) continue;
      for (size_t i = 0; i < r.legs[a].motors.size(); ++i) pair_motors(r.legs[a].motors[i], r.legs[b].motors[i]);
    }
  } else {
    // ---------------------------------------------------------------- no legs
    std::string found = fmt("%zu contact patch%s at rest, ", feet.size(), feet.size() == 1 ? "" : "es");
    found += fmt("the largest %.0f x %.0f mm under a body of %.0f x %.0f x %.0f mm (x, y, z), and no legs above them (",
                 1e3 * (feet[0].max_xz.x() - feet[0].min_xz.x()), 1e3 * (feet[0].max_xz.y() - feet[0].min_xz.y()),
                 1e3 * L, 1e3 * H, 1e3 * W);
    found += r.feet[0].why_no_leg + ")";
    if (!options.along_length_without_legs)
      return Error::invalid(found + "; give the body legs (separate contact patches with the body above them), or "
                                    "allow cables along its length (rig without --legs-only)");
    if (H < 4e-3 || L < 1e-2)
      return Error::invalid(found + fmt("; it is too flat (%.1f mm) or short (%.1f mm) for cables along its sides: "
                                        "give it legs, or route cables by hand in the editor",
                                        1e3 * H, 1e3 * L));
    r.along_length = true;
    const double y = lo.y() + H / 3.0;
    const double x0 = hi.x() - 0.08 * L, x1 = lo.x() + 0.08 * L, xm = 0.5 * (x0 + x1);
    auto side = [&](double zsign, double xa, double xb, int pts_n) {
      std::vector<Eigen::Vector3d> wanted;
      for (int i = 0; i < pts_n; ++i) {
        const double x = xa + (xb - xa) * i / (pts_n - 1.0);
        wanted.emplace_back(x, y, zsign > 0 ? hi.z() + 0.5 * W : lo.z() - 0.5 * W);
      }
      return wanted;
    };
    std::vector<std::pair<int, int>> pairs;
    if (options.cables_per_leg == 2) {
      const int m = std::max(3, (npts + 1) / 2 + 1);
      const int lf = add_cable("left_front", side(+1, x0, xm, m)), rf = add_cable("right_front", side(-1, x0, xm, m));
      const int lh = add_cable("left_hind", side(+1, xm, x1, m)), rh = add_cable("right_hind", side(-1, xm, x1, m));
      pairs = {{lf, rf}, {lh, rh}};
    } else {
      const int ls = add_cable("left_side", side(+1, x0, x1, npts)), rs = add_cable("right_side", side(-1, x0, x1, npts));
      pairs = {{ls, rs}};
    }
    if (r.symmetric)
      for (auto [a, b] : pairs) pair_motors(a, b);
  }

  // gaits' initial keyframes name motors: drop those of motors that are gone
  for (auto& [name, gait] : spec.gaits)
    for (auto it = gait.initial_keyframes.begin(); it != gait.initial_keyframes.end();)
      it = motor_names.count(it->first) ? std::next(it) : gait.initial_keyframes.erase(it);

  // the motor assembly follows the motor count where it was the paper's for the old count (a new
  // design's 0 g for none), and a gait is symmetric where the motors now have mirror partners
  // (only on a body without motors: a robot that has them carries what its designer weighed)
  if (input.motors.empty()) follow_motor_count(spec, 0);
  if (spec.motor_mass.mass != input.motor_mass.mass && spec.motor_mass.nodes.empty()) {
    // an assembly put on by the paper's rule sits over the feet (the highest nodes may be a head)
    const double height = mesh.nodes.col(1).maxCoeff() - mesh.nodes.col(1).minCoeff();
    spec.motor_mass.nodes = assembly_nodes_over_feet(mesh.nodes, surface, std::max(spec.motor_mass.top_band, 0.05 * height));
  }
  if (std::any_of(spec.motors.begin(), spec.motors.end(), [](const MotorSpec& m) { return m.mirror >= 0; }))
    for (auto& [name, gait] : spec.gaits)
      if (input.motors.empty()) gait.symmetric = true;

  if (Status s = validate_robot(spec, BodySource::kGiven); !s)
    return Error{ErrorCode::kInternal, "the rigged robot does not validate: " + s.error().message};
  auto model = compile_model(spec, mesh);
  if (!model) return Error{ErrorCode::kInternal, "the rigged robot does not compile: " + model.error().message};
  return r;
}

}  // namespace sinew
