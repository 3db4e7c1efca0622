#pragma once
// Surface import (assimp), mesh validation reports, tetrahedralization
// (TetGen, guarded), boundary extraction, tet quality, and mesh files
// (Medit .mesh for stored tet meshes, VTU for ParaView).
#include <string>
#include <vector>

#include "common/result.hpp"
#include "mesh/mesh.hpp"

namespace sinew {

enum class UpAxis { kY, kZ, kX };

struct ImportOptions {
  double unit_scale = 1.0;   // multiply file coordinates by this to get metres (0.001 for mm files)
  UpAxis up_axis = UpAxis::kY;  // which file axis points up; the engine's up is +y
};

// reads OBJ, STL, PLY, OFF (anything assimp reads); welds duplicate vertices
// (STL included); merges all meshes of the file into one surface
Result<SurfaceMesh> import_surface(const std::string& path, const ImportOptions& options = {});

struct SurfaceReport {
  int vertices = 0;
  int triangles = 0;
  int degenerate_triangles = 0;   // zero area
  int open_edges = 0;             // edges used by one triangle
  int non_manifold_edges = 0;     // edges used by three or more triangles
  int inconsistent_edges = 0;     // edges whose two triangles disagree on orientation
  bool closed = false;            // no open and no non-manifold edges
  bool outward = false;           // closed and signed volume > 0
  double signed_volume = 0.0;     // [m^3]; negative for an inside-out surface
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero(), bbox_max = Eigen::Vector3d::Zero();
  std::string summary() const;    // human readable, one line per finding
};
SurfaceReport analyze_surface(const SurfaceMesh& surface);

struct TetrahedralizeOptions {
  double max_radius_edge_ratio = 1.414;  // TetGen -q quality bound (>= 1.0; smaller is better shaped)
  double max_volume = 0.0;               // TetGen -a bound per tet [m^3]; 0 means no bound
  bool keep_surface = false;             // TetGen -Y: do not split boundary faces
};

// meshes the interior of a closed, outward surface. Never crashes the process on bad
// input: TetGen's errors are caught and returned with a readable reason.
Result<TetMesh> tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeOptions& options = {});

// the boundary faces of a tet mesh, oriented outward, in a deterministic order
// (sorted by their sorted node triple); indices are node indices of the tet mesh.
// Cables and contact refer to these triangles by index, so the order is part of the file format.
RowMatrixX3i boundary_triangles(const TetMesh& mesh);

struct TetQuality {
  int tets = 0;
  int inverted_or_flat = 0;       // volume <= 0
  double min_volume = 0, max_volume = 0, total_volume = 0;   // [m^3]
  double min_dihedral_deg = 0, max_dihedral_deg = 0;
  double worst_radius_edge_ratio = 0;
  std::string summary() const;
};
TetQuality analyze_tets(const TetMesh& mesh);

// Medit ASCII .mesh (Vertices, Tetrahedra), readable by TetGen and Gmsh
Result<TetMesh> read_medit(const std::string& path);
Status write_medit(const std::string& path, const TetMesh& mesh);

// VTK XML unstructured grid (ASCII) of tets with optional per-node vector fields
struct VtuField {
  std::string name;
  RowMatrixX3d values;  // #N by 3
};
Status write_vtu(const std::string& path, const TetMesh& mesh, const std::vector<VtuField>& point_fields = {});

}  // namespace sinew
