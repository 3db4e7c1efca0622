#pragma once
// A four-legged animal that is none of the shipped robots and not at their scale:
// a body, four legs, a neck, a head and a tail (ellipsoids and capsules blended
// with a smooth minimum), unit-less and about 1.1 units long, y up, facing +x.
// Its surface is the zero set of that implicit function, contoured by marching
// tetrahedra on a grid of `cell` units (the Freudenthal split of each cube, so
// neighbouring cubes agree and the surface is closed and manifold), written as OBJ.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sinew::test {

struct Vec3 {
  double x, y, z;
};
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// signed distance (approximately) to the animal: negative inside
inline double quadruped_distance(Vec3 p) {
  auto ellipsoid = [](Vec3 q, Vec3 c, Vec3 r) {
    const Vec3 d{(q.x - c.x) / r.x, (q.y - c.y) / r.y, (q.z - c.z) / r.z};
    return (std::sqrt(dot(d, d)) - 1.0) * std::min({r.x, r.y, r.z});
  };
  auto capsule = [](Vec3 q, Vec3 a, Vec3 b, double r) {
    const Vec3 ab = b - a, aq = q - a;
    const double t = std::clamp(dot(aq, ab) / dot(ab, ab), 0.0, 1.0);
    const Vec3 d = aq - t * ab;
    return std::sqrt(dot(d, d)) - r;
  };
  auto smin = [](double a, double b, double k) {  // polynomial smooth minimum: blends within k
    const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
    return b + (a - b) * h - k * h * (1 - h);
  };
  double d = ellipsoid(p, {0.0, 0.46, 0.0}, {0.40, 0.15, 0.17});  // body
  for (double sx : {-1.0, 1.0})
    for (double sz : {-1.0, 1.0})  // legs, the front pair a little forward-leaning
      d = smin(d, capsule(p, {0.25 * sx, 0.42, 0.105 * sz}, {0.25 * sx + 0.03, 0.09, 0.115 * sz}, 0.075), 0.05);
  d = smin(d, capsule(p, {0.32, 0.50, 0.0}, {0.45, 0.62, 0.0}, 0.085), 0.05);    // neck
  d = smin(d, ellipsoid(p, {0.52, 0.64, 0.0}, {0.12, 0.09, 0.09}), 0.04);        // head
  d = smin(d, capsule(p, {-0.36, 0.50, 0.0}, {-0.55, 0.60, 0.0}, 0.05), 0.04);  // tail
  return d;
}

// the animal's surface as OBJ text (`vertices` and `triangles` get the counts)
inline std::string quadruped_obj(double cell, int* vertices = nullptr, int* triangles = nullptr) {
  // the grid is turned against the animal (about the axis (1, 2, 3) by 0.3 rad), so no part
  // of the surface is exactly planar across cubes (flat pieces of neighbouring cubes would be
  // coplanar, and a triangle-pair test cannot tell them from crossings)
  const double angle = 0.3, ax = 1 / std::sqrt(14.0), ay = 2 / std::sqrt(14.0), az = 3 / std::sqrt(14.0);
  const double c = std::cos(angle), sn = std::sin(angle), t = 1 - c;
  const double R[3][3] = {{t * ax * ax + c, t * ax * ay - sn * az, t * ax * az + sn * ay},
                          {t * ax * ay + sn * az, t * ay * ay + c, t * ay * az - sn * ax},
                          {t * ax * az - sn * ay, t * ay * az + sn * ax, t * az * az + c}};
  auto turn = [&](Vec3 q) {
    return Vec3{R[0][0] * q.x + R[0][1] * q.y + R[0][2] * q.z, R[1][0] * q.x + R[1][1] * q.y + R[1][2] * q.z,
                R[2][0] * q.x + R[2][1] * q.y + R[2][2] * q.z};
  };
  const Vec3 lo{-0.8, -0.8, -0.8}, hi{0.8, 0.8, 0.8};
  const int nx = static_cast<int>(std::ceil((hi.x - lo.x) / cell)) + 1, ny = static_cast<int>(std::ceil((hi.y - lo.y) / cell)) + 1,
            nz = static_cast<int>(std::ceil((hi.z - lo.z) / cell)) + 1;
  auto index = [&](int i, int j, int k) { return i + nx * (j + ny * k); };
  auto position = [&](int id) {
    const int i = id % nx, j = (id / nx) % ny, k = id / (nx * ny);
    return Vec3{lo.x + i * cell, lo.y + j * cell, lo.z + k * cell};
  };
  // values at the grid nodes, kept off zero so no crossing lies on a node (no zero-length
  // edges); moving them further would fold the surface where it is nearly flat
  std::vector<double> f(static_cast<size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double v = quadruped_distance(turn(position(index(i, j, k))));
        if (std::abs(v) < 1e-4 * cell) v = v < 0 ? -1e-4 * cell : 1e-4 * cell;
        f[index(i, j, k)] = v;
      }
  std::vector<Vec3> verts;
  std::map<std::pair<int, int>, int> on_edge;  // grid edge -> surface vertex
  auto crossing = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = on_edge.find(key);
    if (it != on_edge.end()) return it->second;
    const double t = f[a] / (f[a] - f[b]);
    verts.push_back(position(a) + t * (position(b) - position(a)));
    return on_edge[key] = static_cast<int>(verts.size()) - 1;
  };
  std::vector<std::array<int, 3>> tris;
  // one triangle, turned so its normal points to the outside vertex `out`
  auto emit = [&](int a, int b, int c, int out) {
    const Vec3 n = cross(verts[b] - verts[a], verts[c] - verts[a]);
    if (dot(n, position(out) - verts[a]) < 0) std::swap(b, c);
    tris.push_back({a, b, c});
  };
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i)
        for (const auto& perm : perms) {
          // a Kuhn tet: from the cube's corner (0,0,0) one axis at a time to (1,1,1)
          int c[3] = {0, 0, 0}, v[4];
          v[0] = index(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[perm[s]] = 1;
            v[s + 1] = index(i + c[0], j + c[1], k + c[2]);
          }
          std::vector<int> in, out;
          for (int a : v) (f[a] < 0 ? in : out).push_back(a);
          if (in.empty() || out.empty()) continue;
          if (in.size() == 1) {
            emit(crossing(in[0], out[0]), crossing(in[0], out[1]), crossing(in[0], out[2]), out[0]);
          } else if (in.size() == 3) {
            emit(crossing(out[0], in[0]), crossing(out[0], in[1]), crossing(out[0], in[2]), out[0]);
          } else {  // two in, two out: a quad, as two triangles
            const int p = crossing(in[0], out[0]), q = crossing(in[0], out[1]), r = crossing(in[1], out[1]),
                      s = crossing(in[1], out[0]);
            emit(p, q, r, out[0]);
            emit(p, r, s, out[0]);
          }
        }
  std::string obj = "# a four-legged animal (tests/ui/quadruped_mesh.hpp), unit-less, y up, facing +x\n";
  char line[96];
  for (const Vec3& g : verts) {
    const Vec3 p = turn(g);
    std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", p.x, p.y, p.z);
    obj += line;
  }
  for (const auto& t : tris) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    obj += line;
  }
  if (vertices) *vertices = static_cast<int>(verts.size());
  if (triangles) *triangles = static_cast<int>(tris.size());
  return obj;
}

}  // namespace sinew::test
