#pragma once
// Small meshes built in code, text files for them, and a temporary folder.
#include <stdlib.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh.hpp"

namespace sinew::test {

// a fresh folder under the system temp dir, removed with everything in it
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "sinew-mesh-test-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary);
    out << content;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// axis-aligned box from lo to hi, 8 vertices, 12 triangles, counter-clockwise seen from outside
inline SurfaceMesh box_surface(const Eigen::Vector3d& lo = Eigen::Vector3d::Zero(),
                               const Eigen::Vector3d& hi = Eigen::Vector3d::Ones()) {
  SurfaceMesh s;
  s.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    s.vertices(i, 0) = (i & 1) ? hi.x() : lo.x();
    s.vertices(i, 1) = (i & 2) ? hi.y() : lo.y();
    s.vertices(i, 2) = (i & 4) ? hi.z() : lo.z();
  }
  // quads (outward) split into two triangles each
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  s.triangles.resize(12, 3);
  for (int q = 0; q < 6; ++q) {
    s.triangles.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    s.triangles.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
  }
  return s;
}

// icosahedron subdivided `levels` times, projected on a sphere of `radius`
inline SurfaceMesh icosphere(int levels, double radius = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int idx = static_cast<int>(v.size()) - 1;
      mid.emplace(key, idx);
      return idx;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  SurfaceMesh s;
  s.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) s.vertices.row(static_cast<Eigen::Index>(i)) = radius * v[i].transpose();
  s.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i)
    s.triangles.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return s;
}

inline SurfaceMesh flipped(SurfaceMesh s) {
  s.triangles.col(1).swap(s.triangles.col(2));
  return s;
}

// two surfaces in one mesh (vertices of b renumbered after a's)
inline SurfaceMesh merged(const SurfaceMesh& a, const SurfaceMesh& b) {
  SurfaceMesh s;
  s.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  s.vertices << a.vertices, b.vertices;
  s.triangles.resize(a.triangles.rows() + b.triangles.rows(), 3);
  s.triangles << a.triangles, (b.triangles.array() + static_cast<int>(a.vertices.rows())).matrix();
  return s;
}

// an icosphere stretched into an ellipsoid with these radii about `centre`
inline SurfaceMesh ellipsoid(int levels, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii) {
  SurfaceMesh s = icosphere(levels, 1.0);
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    s.vertices.row(i) = (centre + radii.cwiseProduct(s.vertices.row(i).transpose())).transpose();
  return s;
}

// a four-legged animal of overlapping ellipsoids in one surface (it crosses itself where the
// parts meet, as an export of separate parts does): a body along x, four thin legs standing
// on y = 0 (their lowest points all at the same height), a head, and a tail that crosses the
// rump. `gap` is the room between the left and the right legs [m].
inline SurfaceMesh quadruped_parts(int levels = 3, double gap = 0.01) {
  const double leg_z = 0.5 * gap + 0.006;  // legs 12 mm thick
  SurfaceMesh s = ellipsoid(levels, {0, 0.055, 0}, {0.05, 0.018, 0.022});
  for (double x : {-0.03, 0.03})
    for (double z : {-leg_z, leg_z}) s = merged(s, ellipsoid(levels, {x, 0.03, z}, {0.006, 0.03, 0.006}));
  s = merged(s, ellipsoid(levels, {0.055, 0.068, 0}, {0.016, 0.012, 0.012}));      // head
  s = merged(s, ellipsoid(levels, {-0.055, 0.06, 0.004}, {0.022, 0.004, 0.004}));  // tail through the rump
  return s;
}

// a blocky four-legged animal of 5 mm cubes (26 x 12 x 10 cells: a body on four 2 x 2 legs
// 35 mm long), turned 0.37 rad about the vertical: its faces are flat but, after the turn, coplanar
// only to round-off, which a crossing test must not take for crossings
inline SurfaceMesh turned_block_quadruped() {
  const int nx = 26, ny = 12, nz = 10;
  std::vector<char> filled(nx * ny * nz, 0);
  auto set = [&](int i, int j, int k) { filled[i + nx * (j + ny * k)] = 1; };
  for (int i = 0; i < nx; ++i)
    for (int j = 7; j < ny; ++j)
      for (int k = 0; k < nz; ++k) set(i, j, k);
  for (int i : {1, 2, 22, 23})
    for (int j = 0; j < 7; ++j)
      for (int k : {1, 2, 7, 8}) set(i, j, k);
  // the boundary faces of the filled cells, two outward triangles each
  const double cell = 0.005;
  std::map<std::array<int, 3>, int> index;
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> f;
  auto vertex = [&](int i, int j, int k) {
    auto [it, fresh] = index.emplace(std::array<int, 3>{i, j, k}, static_cast<int>(v.size()));
    if (fresh) v.push_back(cell * Eigen::Vector3d(i, j, k));
    return it->second;
  };
  auto at = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && filled[i + nx * (j + ny * k)];
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!at(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int dir : {-1, 1}) {
            int n[3] = {i, j, k};
            n[axis] += dir;
            if (at(n[0], n[1], n[2])) continue;
            // the face's four corners, counter-clockwise seen from outside
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            int c[4][3];
            for (int q = 0; q < 4; ++q) {
              c[q][0] = i, c[q][1] = j, c[q][2] = k;
              c[q][axis] += dir > 0 ? 1 : 0;
            }
            const int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
            for (int q = 0; q < 4; ++q) c[q][u] += du[q], c[q][w] += dw[q];
            int id[4];
            for (int q = 0; q < 4; ++q) id[q] = vertex(c[q][0], c[q][1], c[q][2]);
            if (dir > 0) {
              f.push_back({id[0], id[1], id[2]});
              f.push_back({id[0], id[2], id[3]});
            } else {
              f.push_back({id[0], id[2], id[1]});
              f.push_back({id[0], id[3], id[2]});
            }
          }
      }
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.37, Eigen::Vector3d::UnitY()).toRotationMatrix();
  SurfaceMesh s;
  s.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) s.vertices.row(static_cast<Eigen::Index>(i)) = (turn * v[i]).transpose();
  s.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) s.triangles.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return s;
}

inline std::string to_obj(const SurfaceMesh& s) {
  std::string out = "# test mesh\n";
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    out += "v " + std::to_string(s.vertices(i, 0)) + " " + std::to_string(s.vertices(i, 1)) + " " +
           std::to_string(s.vertices(i, 2)) + "\n";
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f)
    out += "f " + std::to_string(s.triangles(f, 0) + 1) + " " + std::to_string(s.triangles(f, 1) + 1) + " " +
           std::to_string(s.triangles(f, 2) + 1) + "\n";
  return out;
}

inline std::string to_off(const SurfaceMesh& s) {
  std::string out = "OFF\n" + std::to_string(s.vertices.rows()) + " " + std::to_string(s.triangles.rows()) + " 0\n";
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    out += std::to_string(s.vertices(i, 0)) + " " + std::to_string(s.vertices(i, 1)) + " " +
           std::to_string(s.vertices(i, 2)) + "\n";
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f)
    out += "3 " + std::to_string(s.triangles(f, 0)) + " " + std::to_string(s.triangles(f, 1)) + " " +
           std::to_string(s.triangles(f, 2)) + "\n";
  return out;
}

// ASCII STL: every facet repeats its corners and carries its own normal
inline std::string to_ascii_stl(const SurfaceMesh& s) {
  std::string out = "solid test\n";
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.triangles(f, 0)), b = s.vertices.row(s.triangles(f, 1)),
                          c = s.vertices.row(s.triangles(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    out += "  facet normal " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " + std::to_string(n.z()) +
           "\n    outer loop\n";
    for (const auto* p : {&a, &b, &c})
      out += "      vertex " + std::to_string(p->x()) + " " + std::to_string(p->y()) + " " + std::to_string(p->z()) +
             "\n";
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid test\n";
  return out;
}

inline std::string to_binary_stl(const SurfaceMesh& s) {
  std::string out(80, ' ');
  auto put_u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  auto put_f32 = [&](double d) {
    const float f = static_cast<float>(d);
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32(bits);
  };
  put_u32(static_cast<uint32_t>(s.triangles.rows()));
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.triangles(f, 0)), b = s.vertices.row(s.triangles(f, 1)),
                          c = s.vertices.row(s.triangles(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    for (const auto* p : {&n, &a, &b, &c})
      for (int k = 0; k < 3; ++k) put_f32((*p)(k));
    out.push_back(0);
    out.push_back(0);
  }
  return out;
}

inline double tet_volume(const TetMesh& m, Eigen::Index t) {
  const Eigen::Vector3d p0 = m.nodes.row(m.tets(t, 0));
  return (m.nodes.row(m.tets(t, 1)).transpose() - p0)
             .dot((m.nodes.row(m.tets(t, 2)).transpose() - p0).cross(m.nodes.row(m.tets(t, 3)).transpose() - p0)) /
         6.0;
}

// one regular-ish corner tet, positively oriented
inline TetMesh corner_tet() {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  return m;
}

}  // namespace sinew::test
