#include "mesh/zoo.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include <Eigen/Geometry>

namespace sinew {

double capsule_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  const Eigen::Vector3d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (p - a - t * ab).norm() - radius;
}

double rounded_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                            double rounding) {
  const Eigen::Vector3d inner = (half.array() - rounding).max(0.0).matrix();
  const Eigen::Vector3d q = (p - centre).cwiseAbs() - inner;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - rounding;
}

double ellipsoid_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii) {
  const Eigen::Vector3d d = (p - centre).cwiseQuotient(radii);
  return (d.norm() - 1.0) * radii.minCoeff();
}

double smooth_min(double a, double b, double k) {  // polynomial smooth minimum
  if (!(k > 0)) return std::min(a, b);
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1 - h);
}

SurfaceMesh contour_solid(const ImplicitSolid& solid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell,
                          double turn_rad) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(turn_rad, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  // the grid (in the turned frame) covers the box turned back, with a cell to spare
  Eigen::Vector3d glo = Eigen::Vector3d::Constant(1e300), ghi = Eigen::Vector3d::Constant(-1e300);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d g = R.transpose() * corner;
    glo = glo.cwiseMin(g), ghi = ghi.cwiseMax(g);
  }
  glo.array() -= cell, ghi.array() += cell;
  const int nx = static_cast<int>(std::ceil((ghi.x() - glo.x()) / cell)) + 1;
  const int ny = static_cast<int>(std::ceil((ghi.y() - glo.y()) / cell)) + 1;
  const int nz = static_cast<int>(std::ceil((ghi.z() - glo.z()) / cell)) + 1;
  auto index = [&](int i, int j, int k) { return static_cast<std::int64_t>(i) + nx * (static_cast<std::int64_t>(j) + ny * k); };
  auto grid_point = [&](std::int64_t id) {
    const int i = static_cast<int>(id % nx), j = static_cast<int>((id / nx) % ny), k = static_cast<int>(id / (static_cast<std::int64_t>(nx) * ny));
    return Eigen::Vector3d(glo.x() + i * cell, glo.y() + j * cell, glo.z() + k * cell);
  };
  std::vector<double> f(static_cast<size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::int64_t id = index(i, j, k);
        double v = solid(R * grid_point(id));
        // no crossing exactly on a grid node (it would make a zero-length edge)
        if (std::abs(v) < 1e-4 * cell) v = v < 0 ? -1e-4 * cell : 1e-4 * cell;
        f[id] = v;
      }
  std::vector<Eigen::Vector3d> verts;  // in the grid's frame
  std::unordered_map<std::int64_t, int> on_edge;
  const std::int64_t total = static_cast<std::int64_t>(nx) * ny * nz;
  auto crossing = [&](std::int64_t a, std::int64_t b) {
    const std::int64_t key = std::min(a, b) * total + std::max(a, b);
    auto it = on_edge.find(key);
    if (it != on_edge.end()) return it->second;
    const double t = f[a] / (f[a] - f[b]);
    verts.push_back(grid_point(a) + t * (grid_point(b) - grid_point(a)));
    return on_edge[key] = static_cast<int>(verts.size()) - 1;
  };
  std::vector<std::array<int, 3>> tris;
  auto emit = [&](int a, int b, int c, std::int64_t outside) {  // its normal towards the outside grid node
    const Eigen::Vector3d n = (verts[b] - verts[a]).cross(verts[c] - verts[a]);
    if (n.dot(grid_point(outside) - verts[a]) < 0) std::swap(b, c);
    tris.push_back({a, b, c});
  };
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        int inside = 0;
        for (int c = 0; c < 8; ++c) inside += f[index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))] < 0;
        if (inside == 0 || inside == 8) continue;
        for (const auto& perm : perms) {
          // a Kuhn tet: from the cube's corner (0,0,0) one axis at a time to (1,1,1)
          int c[3] = {0, 0, 0};
          std::int64_t v[4];
          v[0] = index(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[perm[s]] = 1;
            v[s + 1] = index(i + c[0], j + c[1], k + c[2]);
          }
          std::int64_t in[4], out[4];
          int ni = 0, no = 0;
          for (std::int64_t a : v) (f[a] < 0 ? in[ni++] : out[no++]) = a;
          if (ni == 0 || no == 0) continue;
          if (ni == 1) {
            emit(crossing(in[0], out[0]), crossing(in[0], out[1]), crossing(in[0], out[2]), out[0]);
          } else if (ni == 3) {
            emit(crossing(out[0], in[0]), crossing(out[0], in[1]), crossing(out[0], in[2]), out[0]);
          } else {  // two in, two out: a quad, as two triangles
            const int p = crossing(in[0], out[0]), q = crossing(in[0], out[1]), r = crossing(in[1], out[1]),
                      s = crossing(in[1], out[0]);
            emit(p, q, r, out[0]);
            emit(p, r, s, out[0]);
          }
        }
      }
  SurfaceMesh s;
  s.vertices.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (size_t v = 0; v < verts.size(); ++v) s.vertices.row(static_cast<Eigen::Index>(v)) = (R * verts[v]).transpose();
  s.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int a = 0; a < 3; ++a) s.triangles(static_cast<Eigen::Index>(t), a) = tris[t][a];
  return s;
}

namespace {

using V = Eigen::Vector3d;

struct Quadruped {
  double length = 1.0, width = 0.4;  // of the body
  double leg_radius = 0.07, leg_height = 0.3, body_thickness = 0.18;
  bool head = false;                  // a head on a neck, forward and up
  double head_size = 0.14;
};

ImplicitSolid quadruped(const Quadruped& q) {
  return [q](const V& p) {
    const double top = q.leg_height + q.body_thickness;
    double d = rounded_box_distance(p, V(0, q.leg_height + 0.5 * q.body_thickness, 0),
                                    V(0.5 * q.length, 0.5 * q.body_thickness, 0.5 * q.width),
                                    0.3 * std::min(q.body_thickness, q.width));
    const double lx = 0.5 * q.length - 1.3 * q.leg_radius, lz = 0.5 * q.width - 1.1 * q.leg_radius;
    for (double sx : {-1.0, 1.0})
      for (double sz : {-1.0, 1.0})
        d = smooth_min(d, capsule_distance(p, V(sx * lx, top - 0.3 * q.body_thickness, sz * lz), V(sx * lx, q.leg_radius, sz * lz),
                                           q.leg_radius),
                       0.03);
    if (q.head) {
      const V neck0(0.4 * q.length, top - 0.3 * q.body_thickness, 0);
      const V head_c(0.5 * q.length + 1.6 * q.head_size, top + 1.2 * q.head_size, 0);
      d = smooth_min(d, capsule_distance(p, neck0, head_c, 0.45 * q.head_size), 0.04);
      d = smooth_min(d, ellipsoid_distance(p, head_c, V(1.3, 1.0, 1.0) * q.head_size), 0.04);
    }
    return d;
  };
}

ZooDesign quadruped_design(const std::string& name, const std::string& what, const Quadruped& q, bool may_not_stand = false) {
  ZooDesign z;
  z.name = name;
  z.description = what;
  z.solid = quadruped(q);
  const double front = q.head ? 0.5 * q.length + 3.0 * q.head_size : 0.5 * q.length;
  // (a thick leg's top, its radius over the hip, may stand above the body's back)
  const double top = std::max(q.leg_height + q.body_thickness + (q.head ? 2.3 * q.head_size : 0.0),
                              q.leg_height + 0.7 * q.body_thickness + q.leg_radius);
  z.lo = V(-0.5 * q.length - 0.05, -0.05, -0.5 * q.width - 0.05);
  z.hi = V(front + 0.05, top + 0.05, 0.5 * q.width + 0.05);
  z.may_not_stand = may_not_stand;
  return z;
}

}  // namespace

std::vector<ZooDesign> zoo_designs() {
  std::vector<ZooDesign> zoo;
  {
    Quadruped q;
    q.length = 1.4, q.width = 0.36;
    zoo.push_back(quadruped_design("quadruped-long", "a long low body (1.4 x 0.36) on four legs at its corners", q));
  }
  {
    Quadruped q;
    q.length = 0.6, q.width = 0.45;
    zoo.push_back(quadruped_design("quadruped-short", "a short body (0.6 x 0.45): its legs are half its length tall", q));
  }
  {
    Quadruped q;
    q.length = 0.9, q.width = 0.8;
    zoo.push_back(quadruped_design("quadruped-wide", "a body nearly as wide as long (0.9 x 0.8)", q));
  }
  {
    Quadruped q;
    q.length = 1.0, q.width = 0.2, q.leg_radius = 0.035, q.leg_height = 0.35;
    zoo.push_back(quadruped_design("quadruped-narrow", "a narrow body (1.0 x 0.2) on tall legs close together", q));
  }
  {
    Quadruped q;
    q.length = 1.0, q.width = 0.4, q.leg_radius = 0.035, q.leg_height = 0.4;
    zoo.push_back(quadruped_design("quadruped-thin-legs", "thin tall legs (radius 0.035 of a 1.0 body)", q));
  }
  {
    Quadruped q;
    q.length = 1.0, q.width = 0.6, q.leg_radius = 0.13, q.leg_height = 0.25;  // (apart: a leg's width is 4.4 radii of the body's)
    zoo.push_back(quadruped_design("quadruped-thick-legs", "thick short legs (radius 0.13 of a 1.0 body)", q));
  }
  {
    Quadruped q;
    q.length = 0.7, q.width = 0.4, q.head = true, q.head_size = 0.2;
    zoo.push_back(quadruped_design("quadruped-big-head", "a large head on a neck well ahead of its front legs", q, true));
  }
  {
    ZooDesign z;
    z.name = "hexapod";
    z.description = "an ellipsoid body on six splayed legs, three a side";
    z.solid = [](const V& p) {
      double d = ellipsoid_distance(p, V(0, 0.32, 0), V(0.5, 0.12, 0.18));
      for (double x : {-0.32, 0.0, 0.32})
        for (double sz : {-1.0, 1.0}) {
          const V hip(x, 0.32, sz * 0.1), knee(x * 1.1, 0.4, sz * 0.36), foot(x * 1.25, 0.05, sz * 0.52);
          d = smooth_min(d, capsule_distance(p, hip, knee, 0.055), 0.03);
          d = smooth_min(d, capsule_distance(p, knee, foot, 0.05), 0.03);
        }
      return d;
    };
    z.lo = V(-0.6, -0.05, -0.65), z.hi = V(0.6, 0.52, 0.65);
    zoo.push_back(z);
  }
  {
    ZooDesign z;
    z.name = "starfish";
    z.description = "a radial starfish: a central disc and five arched arms, one pointing forward";
    z.solid = [](const V& p) {
      double d = ellipsoid_distance(p, V(0, 0.24, 0), V(0.2, 0.1, 0.2));
      for (int a = 0; a < 5; ++a) {
        const double t = 2 * M_PI * a / 5, c = std::cos(t), s = std::sin(t);
        const V root(0.1 * c, 0.24, 0.1 * s), mid(0.32 * c, 0.22, 0.32 * s), tip(0.52 * c, 0.045, 0.52 * s);
        d = smooth_min(d, capsule_distance(p, root, mid, 0.08), 0.04);
        d = smooth_min(d, capsule_distance(p, mid, tip, 0.05), 0.03);
      }
      return d;
    };
    z.lo = V(-0.55, -0.05, -0.6), z.hi = V(0.65, 0.4, 0.6);
    zoo.push_back(z);
  }
  {
    ZooDesign z;
    z.name = "inchworm";
    z.description = "an inchworm: a body arched along its length over two feet";
    z.solid = [](const V& p) {
      double d = 1e300;
      const int n = 10;
      V prev;
      for (int i = 0; i <= n; ++i) {  // the arch, from its back foot to its front foot
        const double a = M_PI * (0.92 - 0.84 * i / n);
        const V q(0.36 * std::cos(a), 0.08 + 0.3 * std::sin(a), 0);
        if (i > 0) d = std::min(d, capsule_distance(p, prev, q, 0.07));
        prev = q;
      }
      for (double sx : {-1.0, 1.0}) d = smooth_min(d, rounded_box_distance(p, V(sx * 0.38, 0.045, 0), V(0.11, 0.045, 0.1), 0.03), 0.04);
      return d;
    };
    z.lo = V(-0.55, -0.05, -0.15), z.hi = V(0.55, 0.5, 0.15);
    zoo.push_back(z);
  }
  {
    ZooDesign z;
    z.name = "biped";
    z.description = "a biped: a torso on two legs, each on a wide flat foot";
    z.solid = [](const V& p) {
      double d = rounded_box_distance(p, V(0, 0.72, 0), V(0.16, 0.18, 0.2), 0.06);
      for (double sz : {-1.0, 1.0}) {
        d = smooth_min(d, capsule_distance(p, V(0, 0.6, sz * 0.12), V(0, 0.12, sz * 0.13), 0.07), 0.04);
        d = smooth_min(d, rounded_box_distance(p, V(0.04, 0.045, sz * 0.14), V(0.3, 0.045, 0.11), 0.03), 0.04);
      }
      return d;
    };
    z.lo = V(-0.35, -0.05, -0.32), z.hi = V(0.4, 0.96, 0.32);
    zoo.push_back(z);
  }
  return zoo;
}

const ZooDesign* find_zoo_design(const std::vector<ZooDesign>& zoo, const std::string& name) {
  for (const ZooDesign& z : zoo)
    if (z.name == name) return &z;
  return nullptr;
}

SurfaceMesh zoo_surface(const ZooDesign& design, double cell_fraction) {
  const double size = (design.hi - design.lo).maxCoeff();
  // soles cut flat at y = kSole: a plane is contoured exactly (its crossings lie on it), so
  // every foot touches the ground however coarse the grid (rounded soles on a coarse grid end
  // millimetres apart in height, and the higher ones never touch)
  constexpr double kSole = 0.012;
  const ImplicitSolid& solid = design.solid;
  return contour_solid([&solid](const Eigen::Vector3d& p) { return std::max(solid(p), kSole - p.y()); }, design.lo,
                       design.hi, std::max(cell_fraction, 1e-3) * size);
}

}  // namespace sinew
