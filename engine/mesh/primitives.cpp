#include "mesh/primitives.hpp"

#include <Eigen/Dense>
#include <array>
#include <map>

namespace sinew {

TetMesh make_box_tets(const Eigen::Vector3d& size, int nx, int ny, int nz, const Eigen::Vector3d& origin) {
  TetMesh m;
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  m.nodes.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.nodes.row(id(i, j, k)) = origin + Eigen::Vector3d(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz);
  // Kuhn: the 6 tets of a cube share the main diagonal from corner 0 to corner 7;
  // each follows one monotone path 0 -> a -> b -> 7 along the cube edges
  static const int paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
  m.tets.resize(6 * nx * ny * nz, 4);
  int t = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        auto corner = [&](int c) { return id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)); };
        for (const auto& p : paths) {
          Eigen::Vector4i tet(corner(0), corner(p[0]), corner(p[1]), corner(7));
          Eigen::Matrix3d D;
          for (int c = 0; c < 3; ++c) D.col(c) = (m.nodes.row(tet[c + 1]) - m.nodes.row(tet[0])).transpose();
          if (D.determinant() < 0) std::swap(tet[1], tet[2]);
          m.tets.row(t++) = tet.transpose();
        }
      }
  return m;
}

bool VoxelShape::at(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
  return filled[i + nx * (j + ny * k)] != 0;
}

void VoxelShape::set(int i, int j, int k, bool value) {
  if (filled.empty()) filled.assign(static_cast<size_t>(nx) * ny * nz, 0);
  filled[i + nx * (j + ny * k)] = value ? 1 : 0;
}

SurfaceMesh voxel_surface(const VoxelShape& s) {
  std::map<std::array<int, 3>, int> vid;
  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> tris;
  auto vertex = [&](int i, int j, int k) {
    auto [it, inserted] = vid.try_emplace({i, j, k}, static_cast<int>(verts.size()));
    if (inserted) verts.push_back(s.origin + s.cell * Eigen::Vector3d(i, j, k));
    return it->second;
  };
  // for each filled cell and each of its 6 faces whose neighbour is empty, emit the
  // face as two triangles, counter-clockwise seen from outside
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        if (!s.at(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            int d[3] = {0, 0, 0};
            d[axis] = side ? 1 : -1;
            if (s.at(i + d[0], j + d[1], k + d[2])) continue;
            // the face lies at offset `side` along `axis`; u, v span it
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            auto corner = [&](int a, int b) {
              int c[3] = {i, j, k};
              c[axis] += side;
              c[u] += a;
              c[v] += b;
              return vertex(c[0], c[1], c[2]);
            };
            const int q0 = corner(0, 0), q1 = corner(1, 0), q2 = corner(1, 1), q3 = corner(0, 1);
            // (u, v, axis) is right-handed, so q0 q1 q2 is counter-clockwise seen from +axis
            if (side) {
              tris.emplace_back(q0, q1, q2);
              tris.emplace_back(q0, q2, q3);
            } else {
              tris.emplace_back(q0, q2, q1);
              tris.emplace_back(q0, q3, q2);
            }
          }
      }
  SurfaceMesh out;
  out.vertices.resize(static_cast<int>(verts.size()), 3);
  for (size_t a = 0; a < verts.size(); ++a) out.vertices.row(a) = verts[a].transpose();
  out.triangles.resize(static_cast<int>(tris.size()), 3);
  for (size_t a = 0; a < tris.size(); ++a) out.triangles.row(a) = tris[a].transpose();
  return out;
}

}  // namespace sinew
