// Boundary faces of a tet mesh: faces used by exactly one tet, oriented outward,
// sorted by their sorted node triple (the order is part of the file format).
#include <algorithm>
#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"

namespace sinew {

RowMatrixX3i boundary_triangles(const TetMesh& mesh) {
  struct Face {
    std::array<int, 3> key;       // sorted nodes
    std::array<int, 3> oriented;  // outward order
  };
  // faces opposite node 3, 2, 1, 0 of a positively oriented tet, each seen from outside
  static constexpr int kFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::vector<Face> faces;
  faces.reserve(static_cast<size_t>(mesh.tets.rows()) * 4);
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    std::array<int, 4> n{mesh.tets(t, 0), mesh.tets(t, 1), mesh.tets(t, 2), mesh.tets(t, 3)};
    const Eigen::Vector3d p0 = mesh.nodes.row(n[0]).transpose();
    const double det = (mesh.nodes.row(n[1]).transpose() - p0)
                           .dot((mesh.nodes.row(n[2]).transpose() - p0).cross(mesh.nodes.row(n[3]).transpose() - p0));
    if (det < 0) std::swap(n[2], n[3]);  // treat an inverted tet as its mirror so faces still point away from it
    for (const auto& f : kFaces) {
      Face face;
      face.oriented = {n[f[0]], n[f[1]], n[f[2]]};
      face.key = face.oriented;
      std::sort(face.key.begin(), face.key.end());
      // rotate (never reflect) so the smallest index comes first
      while (face.oriented[0] != face.key[0]) std::rotate(face.oriented.begin(), face.oriented.begin() + 1, face.oriented.end());
      faces.push_back(face);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.key != b.key ? a.key < b.key : a.oriented < b.oriented;
  });
  std::vector<std::array<int, 3>> boundary;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 1) boundary.push_back(faces[i].oriented);
    i = j;
  }
  RowMatrixX3i out(static_cast<Eigen::Index>(boundary.size()), 3);
  for (size_t i = 0; i < boundary.size(); ++i)
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = boundary[i][k];
  return out;
}

}  // namespace sinew
