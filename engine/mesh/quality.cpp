// Tet quality: volumes, inverted elements, dihedral angles, radius-edge ratio.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"

namespace sinew {

TetQuality analyze_tets(const TetMesh& mesh) {
  TetQuality q;
  q.tets = static_cast<int>(mesh.tets.rows());
  if (q.tets == 0) return q;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  q.min_volume = kInf;
  q.max_volume = -kInf;
  q.min_dihedral_deg = kInf;
  q.max_dihedral_deg = -kInf;
  // edge (i, j) lies between the faces opposite the two other nodes k, l
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                       {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = mesh.nodes.row(mesh.tets(t, k)).transpose();
    const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
    const double det = a.dot(b.cross(c));
    const double volume = det / 6.0;
    q.total_volume += volume;
    q.min_volume = std::min(q.min_volume, volume);
    q.max_volume = std::max(q.max_volume, volume);
    if (volume <= 0) ++q.inverted_or_flat;

    // face normals (any consistent orientation: the angle between them is what matters)
    Eigen::Vector3d normal[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& u = p[(k + 1) % 4];
      const Eigen::Vector3d& v = p[(k + 2) % 4];
      const Eigen::Vector3d& w = p[(k + 3) % 4];
      normal[k] = (v - u).cross(w - u);
      if ((p[k] - u).dot(normal[k]) > 0) normal[k] = -normal[k];  // point away from the opposite node
    }
    for (const auto& e : kEdges) {
      const double nk = normal[e[2]].norm(), nl = normal[e[3]].norm();
      double angle = 0.0;
      if (nk > 0 && nl > 0) {
        const double cosine = std::clamp(normal[e[2]].dot(normal[e[3]]) / (nk * nl), -1.0, 1.0);
        angle = (3.14159265358979323846 - std::acos(cosine)) * kRadToDeg;
      }
      q.min_dihedral_deg = std::min(q.min_dihedral_deg, angle);
      q.max_dihedral_deg = std::max(q.max_dihedral_deg, angle);
    }

    double shortest2 = kInf;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) shortest2 = std::min(shortest2, (p[i] - p[j]).squaredNorm());
    double ratio = kInf;
    if (det != 0 && shortest2 > 0) {
      const Eigen::Vector3d offset =
          (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)) / (2.0 * det);
      ratio = offset.norm() / std::sqrt(shortest2);
    }
    q.worst_radius_edge_ratio = std::max(q.worst_radius_edge_ratio, ratio);
  }
  return q;
}

std::string TetQuality::summary() const {
  char buf[512];
  if (tets == 0) return "no tetrahedra\n";
  std::snprintf(buf, sizeof buf,
                "%d tetrahedra, total volume %.6g m^3\n"
                "tet volume from %.6g to %.6g m^3\n"
                "dihedral angles from %.2f to %.2f degrees\n"
                "worst radius-edge ratio %.4g\n",
                tets, total_volume, min_volume, max_volume, min_dihedral_deg, max_dihedral_deg,
                worst_radius_edge_ratio);
  std::string s = buf;
  if (inverted_or_flat > 0)
    s += std::to_string(inverted_or_flat) +
         " tetrahedra are inverted or flat (volume <= 0): the mesh cannot be simulated, remesh it\n";
  return s;
}

}  // namespace sinew
