#pragma once
// Surface import (assimp), mesh validation reports, tetrahedralization
// (TetGen, guarded), boundary extraction, tet quality, and mesh files
// (Medit .mesh for stored tet meshes, VTU for ParaView).
#include <array>
#include <atomic>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/field.hpp"
#include "common/result.hpp"
#include "mesh/mesh.hpp"

namespace sinew {

// an axis of a mesh file, with its sign (what points up, what points forward)
enum class UpAxis { kY, kZ, kX, kNegY, kNegZ, kNegX };
inline std::span<const EnumWord<UpAxis>> enum_words(UpAxis) {
  static constexpr EnumWord<UpAxis> w[] = {{UpAxis::kX, "x"},   {UpAxis::kY, "y"},   {UpAxis::kZ, "z"},
                                           {UpAxis::kNegX, "-x"}, {UpAxis::kNegY, "-y"}, {UpAxis::kNegZ, "-z"}};
  return w;
}
Eigen::Vector3d axis_vector(UpAxis a);  // the file axis as a unit vector of the file's frame
// the rotation from a file's frame to the engine's (+y up, +x forward, the walking direction):
// `up` becomes +y and `forward` +x; without a forward axis, the file's x (its y for an x-up
// file) stays forward, as imports always did. Refused when forward is not square to up.
Result<Eigen::Matrix3d> file_rotation(UpAxis up, std::optional<UpAxis> forward);

struct ImportOptions {
  double unit_scale = 1.0;   // multiply file coordinates by this to get metres (0.001 for mm files)
  UpAxis up_axis = UpAxis::kY;  // which file axis points up; the engine's up is +y
  // which file axis points forward (turned about the vertical to the engine's +x, the
  // direction the robot walks); absent: the file's x, or -y for an x-up file
  std::optional<UpAxis> forward_axis = std::nullopt;
  // > 0: scale the surface instead so that its longest horizontal extent (x or z, once
  // turned upright) is this long [m] (unit_scale is then ignored): for unit-less files
  double fit_length = 0.0;
  bool on_ground = false;    // move it so its lowest point is on the ground (y = 0), centred over x = z = 0
  // limits, checked before the heavy work: file size before parsing, faces before welding
  int max_faces = 200000;                    // more faces are refused: decimate the mesh first
  long long max_file_bytes = 256ll << 20;    // larger files are refused before they are read
  // guard: assimp runs in a child process, so a crash or hang inside it is an error
  bool isolate = true;
  double time_limit_s = 60.0;                // wall-clock cap with isolate [s]; 0 means none
  const std::atomic<bool>* cancel = nullptr;  // with isolate: set to true to stop the import (kCancelled)
  bool operator==(const ImportOptions&) const = default;
};

// reads OBJ, STL, PLY, OFF (anything assimp reads); welds duplicate vertices
// (STL included); merges all meshes of the file into one surface
Result<SurfaceMesh> import_surface(const std::string& path, const ImportOptions& options = {});

// the same from bytes in memory (guarded like a file when options.isolate); format_hint
// is the file extension without the dot ("obj", "stl", "ply", "off")
Result<SurfaceMesh> import_surface_from_memory(const void* data, size_t size, const std::string& format_hint,
                                               const ImportOptions& options = {});

// a surface's longest horizontal extent: the larger of its x and z sizes [m]
double horizontal_extent(const SurfaceMesh& surface);
// the scale that makes a surface's longest horizontal extent `length` (0 if it has none)
double fit_scale(const SurfaceMesh& surface, double length);
// where a surface goes: p' = scale * p + offset
struct SurfacePlacement {
  double scale = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * p + offset; }
  Eigen::Vector3d invert(const Eigen::Vector3d& p) const { return (p - offset) / scale; }
};
// scaled by `scale` and, with on_ground, moved so its lowest point is at y = 0 and its
// bounding box centred over x = z = 0
SurfacePlacement place_surface(const SurfaceMesh& surface, double scale, bool on_ground);
SurfaceMesh placed(const SurfaceMesh& surface, const SurfacePlacement& placement);

struct SurfaceReport {
  int vertices = 0;
  int triangles = 0;
  int degenerate_triangles = 0;   // zero area
  int open_edges = 0;             // edges used by one triangle
  int non_manifold_edges = 0;     // edges used by three or more triangles
  int inconsistent_edges = 0;     // edges whose two triangles disagree on orientation
  std::vector<std::array<int, 2>> problem_edges;  // the open and non-manifold edges (vertex pairs), to show them
  int duplicate_vertices = 0;     // vertices at exactly the position of another vertex
  int duplicate_triangles = 0;    // triangles over the same three vertices as an earlier one
  int components = 0;             // edge-connected parts
  bool closed = false;            // no open and no non-manifold edges
  bool outward = false;           // closed and signed volume > 0
  bool inside_out = false;        // closed and signed volume < 0 (normals point inward)
  bool zero_volume = false;       // closed but encloses (almost) nothing: flat or folded
  double signed_volume = 0.0;     // [m^3]; negative for an inside-out surface
  // pairs of triangles that share no vertex and cross each other (spatial grid, bounded cost)
  bool self_intersections_checked = false;  // false: not asked for, or the test budget ran out
  int self_intersections = 0;
  bool self_intersections_capped = false;   // counting stopped at SurfaceCheckOptions::max_intersections
  int first_intersection[2] = {-1, -1};     // the first crossing pair found (triangle indices)
  std::vector<std::array<int, 2>> crossing_pairs;  // every crossing pair found (triangle indices), to show them
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero(), bbox_max = Eigen::Vector3d::Zero();
  std::string summary() const;    // human readable, one line per finding
};

struct SurfaceCheckOptions {
  bool self_intersections = true;       // run the triangle-triangle test
  long long max_pair_tests = 20000000;  // budget of exact pair tests; beyond it the check is left incomplete
  int max_intersections = 1000;         // stop counting crossings here
};
SurfaceReport analyze_surface(const SurfaceMesh& surface, const SurfaceCheckOptions& options = {});

// the safe repairs: no vertex moves (except onto a weld partner within weld_tolerance)
struct RepairOptions {
  bool weld_vertices = true;          // merge vertices closer than weld_tolerance
  double weld_tolerance = 0.0;        // relative to the bounding box diagonal; 0: exact duplicates only
  bool remove_degenerate = true;      // drop triangles that use a vertex twice (after welding)
  bool remove_duplicates = true;      // drop repeated triangles over the same three vertices
  bool fix_orientation = true;        // make each part consistently oriented, then outward if closed
};
struct RepairReport {
  int welded_vertices = 0;
  int removed_degenerate = 0;
  int removed_duplicates = 0;
  int flipped_triangles = 0;          // to agree with their neighbours, or whole parts turned outward
  int removed_unused_vertices = 0;
  int unresolved_orientation = 0;     // edges still inconsistent (a Moebius-like part cannot be oriented)
  bool changed() const {
    return welded_vertices + removed_degenerate + removed_duplicates + flipped_triangles + removed_unused_vertices > 0;
  }
  std::string summary() const;
};
SurfaceMesh repair_surface(const SurfaceMesh& surface, const RepairOptions& options = {},
                           RepairReport* report = nullptr);

struct TetrahedralizeOptions {
  double max_radius_edge_ratio = 1.414;  // TetGen -q quality bound (>= 1.0; smaller is better shaped)
  // TetGen -q's second bound: the smallest dihedral angle [deg] refinement aims for (0: none).
  // The radius-edge bound alone leaves slivers (four nearly coplanar nodes, dihedral angles
  // near 0 and 180 degrees), which make the elastic energy stiff and the Newton steps small
  double min_dihedral_deg = 0.0;
  double max_volume = 0.0;               // TetGen -a bound per tet [m^3]; 0 means no bound
  bool keep_surface = false;             // TetGen -Y: do not split boundary faces
  // guard: TetGen runs in a child process, so its crashes, aborts and endless loops
  // come back as errors; the time cap and the cancel flag stop it
  bool isolate = true;                        // false: run TetGen in this process (its asserts can abort it)
  double time_limit_s = 60.0;                 // wall-clock cap [s]; 0 means none
  const std::atomic<bool>* cancel = nullptr;  // set to true from another thread to stop meshing (kCancelled)
  int max_faces = 200000;                     // larger surfaces are refused before any work; decimate them first
  // > 0: a node budget. Settings are coarsened (a larger volume bound, then keeping the
  // surface triangles, then a looser quality bound) until the mesh has at most this many
  // nodes, and a surface with more vertices than about half of it is simplified first
  // (simplify_surface). The shipped robots have 400-800 nodes.
  int max_nodes = 0;
  bool operator==(const TetrahedralizeOptions&) const = default;
};

// what tetrahedralize did to meet a node budget
struct TetrahedralizeReport {
  int surface_vertices = 0;             // of the given surface
  int simplified_vertices = 0;          // after simplification (= surface_vertices if none)
  int kept_for_crossings = 0;           // vertices simplification kept because collapsing them crossed the surface
  std::string switches;                 // TetGen's switches for the mesh returned
  int attempts = 0;                     // TetGen runs
  std::string summary() const;          // one line for a designer
};

// meshes the interior of a closed, outward surface. Never crashes the process on bad
// input: TetGen's errors are caught and returned with a readable reason, and with
// isolate (the default) a crash, abort or hang inside TetGen is an error too.
Result<TetMesh> tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeOptions& options = {},
                               TetrahedralizeReport* report = nullptr);

// a closed surface with at most max_vertices vertices: edges collapsed by quadric error
// (Garland-Heckbert), never one that would open, fold or turn over the surface, so it may
// stop above max_vertices. A surface that is not clean and closed is returned unchanged.
// What placement gave it is kept: the vertices on its lowest level (within 0.1% of the
// size) never move up, and the extreme vertices in x and z (its length) stay. A
// simplified surface never crosses itself where the input did not: where one would, the
// vertices around the crossing are kept and it is simplified again (less there).
struct SimplifyReport {
  int vertices_before = 0, vertices_after = 0;
  int rounds = 0;              // simplifications run (1 + those redone around crossings)
  int kept_for_crossings = 0;  // vertices kept because collapsing them made the surface cross itself
  bool crossing = false;       // the result still crosses itself (the input did, or the rounds ran out)
};
SurfaceMesh simplify_surface(const SurfaceMesh& surface, int max_vertices, SimplifyReport* report = nullptr);
// the same closed surface with better shaped triangles and the same vertices: edges flipped
// where two nearly coplanar triangles get a larger smallest angle from the other diagonal,
// and each vertex moved towards its neighbours' centroid along the surface, then back onto
// `reference` (the surface it approximates). TetGen refines skinny surface triangles and
// sharp input angles with many extra nodes, and keeps slivers against them. A surface that
// is not clean and closed, or one the relaxation would fold, is returned unchanged.
SurfaceMesh relax_surface(const SurfaceMesh& surface, const SurfaceMesh& reference, int iterations = 5);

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
Result<TetMesh> parse_medit(const std::string& text, const std::string& source = "mesh");  // the file's content
Status write_medit(const std::string& path, const TetMesh& mesh);

// VTK XML unstructured grid (ASCII) of tets with optional per-node vector fields
struct VtuField {
  std::string name;
  RowMatrixX3d values;  // #N by 3
};
Status write_vtu(const std::string& path, const TetMesh& mesh, const std::vector<VtuField>& point_fields = {});

}  // namespace sinew
