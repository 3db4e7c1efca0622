// Tetrahedralization with the TetGen 1.5 library, guarded: the input surface is
// validated first, TetGen's errors become values, and the output is cleaned up
// (positive orientation, no unused nodes).
#include <cmath>
#include <cstdio>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"

// The header defines terminatetetgen() inline; that version frees the mesh and then
// throws, and the tetgenmesh destructor frees it again while unwinding (SIGSEGV).
// Rename the header's copy out of the way and define our own below: the library calls
// the function through the dynamic symbol table, so this definition takes precedence.
#define terminatetetgen sinew_unused_header_terminatetetgen
#include <tetgen.h>
#undef terminatetetgen

// only throws the code; the tetgenmesh destructor releases the memory once
void terminatetetgen(tetgenmesh* /*mesh*/, int x) { throw x; }

namespace sinew {
namespace {

std::string tetgen_reason(int code) {
  switch (code) {
    case 1: return "TetGen ran out of memory; use a larger max_volume or a coarser surface";
    case 2: return "TetGen hit an internal error; try a slightly different max_radius_edge_ratio or remesh the surface";
    case 3:
      return "the surface intersects itself (two parts overlap or faces cross); union the parts into one "
             "solid or repair the self-intersections in your mesh tool";
    case 4:
      return "the surface has a very small feature (nearly touching vertices or edges); remesh it more uniformly "
             "or remove tiny faces";
    case 5:
      return "two faces of the surface are very close to each other or overlap; remove duplicate faces or "
             "thicken thin walls; keep_surface may help";
    case 10: return "TetGen rejected the input surface (empty or invalid facets); check the surface with analyze_surface";
    default: return "TetGen failed with error code " + std::to_string(code);
  }
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::mutex& tetgen_mutex() {
  static std::mutex m;  // TetGen keeps global state (exact predicates); one call at a time
  return m;
}

}  // namespace

Result<TetMesh> tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeOptions& options) {
  if (!(std::isfinite(options.max_radius_edge_ratio) && options.max_radius_edge_ratio >= 1.0)) {
    return Error::invalid("tetrahedralize: max_radius_edge_ratio " + number(options.max_radius_edge_ratio) +
                          " must be at least 1.0 (1.414 is a good default; smaller values may never finish)");
  }
  if (!(std::isfinite(options.max_volume) && options.max_volume >= 0.0)) {
    return Error::invalid("tetrahedralize: max_volume " + number(options.max_volume) +
                          " must be 0 (no bound) or a positive volume in m^3");
  }

  const SurfaceReport report = analyze_surface(surface);
  if (report.triangles == 0) return Error::meshing("tetrahedralize: the surface has no triangles");
  if (!surface.vertices.allFinite()) return Error::meshing("tetrahedralize: the surface has NaN or infinite vertices");
  if (report.degenerate_triangles > 0 || report.open_edges > 0 || report.non_manifold_edges > 0 ||
      report.inconsistent_edges > 0) {
    std::string m = "tetrahedralize: the surface is not a clean closed solid (" +
                    std::to_string(report.triangles) + " triangles):";
    auto add = [&m](int count, const char* what) {
      if (count <= 0) return;
      m += ' ';
      m += std::to_string(count);
      m += what;
    };
    add(report.degenerate_triangles, " degenerate triangles;");
    add(report.open_edges, " open edges (holes);");
    add(report.non_manifold_edges, " non-manifold edges;");
    add(report.inconsistent_edges, " inconsistently oriented edges;");
    m += " repair it (close holes, remove zero-area faces, separate touching parts, unify normals) and import again";
    return Error::meshing(m);
  }
  const double diagonal = (report.bbox_max - report.bbox_min).norm();
  if (!(std::abs(report.signed_volume) > 1e-12 * diagonal * diagonal * diagonal)) {
    return Error::meshing("tetrahedralize: the closed surface encloses no volume (" + number(report.signed_volume) +
                          " m^3 for a " + number(diagonal) + " m bounding box diagonal); it is flat or folded onto "
                          "itself, check the export");
  }
  const bool flip = report.signed_volume < 0.0;  // inside out: mesh the reversed surface

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(surface.vertices.rows());
  in.pointlist = new REAL[static_cast<size_t>(in.numberofpoints) * 3];
  for (int i = 0; i < in.numberofpoints; ++i)
    for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = surface.vertices(i, k);
  in.numberoffacets = static_cast<int>(surface.triangles.rows());
  in.facetlist = new tetgenio::facet[static_cast<size_t>(in.numberoffacets)];
  in.facetmarkerlist = nullptr;
  for (int f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    facet.polygonlist[0].vertexlist[0] = surface.triangles(f, 0);
    facet.polygonlist[0].vertexlist[1] = surface.triangles(f, flip ? 2 : 1);
    facet.polygonlist[0].vertexlist[2] = surface.triangles(f, flip ? 1 : 2);
  }

  std::string switches = "pzq" + number(options.max_radius_edge_ratio);
  if (options.max_volume > 0.0) switches += "a" + number(options.max_volume);
  if (options.keep_surface) switches += "Y";
  switches += "Q";

  {
    std::lock_guard<std::mutex> lock(tetgen_mutex());
    try {
      ::tetrahedralize(switches.data(), &in, &out);
    } catch (int code) {
      return Error::meshing("tetrahedralize (TetGen -" + switches + ", " + std::to_string(report.triangles) +
                            " triangles) failed: " + tetgen_reason(code));
    } catch (const std::bad_alloc&) {
      return Error::meshing("tetrahedralize (TetGen -" + switches + ") ran out of memory: " + tetgen_reason(1));
    } catch (...) {
      return Error::meshing("tetrahedralize (TetGen -" + switches + ") failed with an unexpected exception");
    }
  }
  if (out.numberoftetrahedra <= 0 || out.tetrahedronlist == nullptr || out.pointlist == nullptr) {
    return Error::meshing("tetrahedralize: TetGen produced no tetrahedra from " + std::to_string(report.triangles) +
                          " triangles; the surface probably does not enclose a solid (check it for holes)");
  }
  const int corners = out.numberofcorners;
  const int first = out.firstnumber;

  // keep used nodes only, in TetGen's order
  std::vector<int> new_index(static_cast<size_t>(out.numberofpoints), -1);
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    for (int k = 0; k < 4; ++k) {
      const int v = out.tetrahedronlist[corners * t + k] - first;
      if (v < 0 || v >= out.numberofpoints) {
        return Error::meshing("tetrahedralize: TetGen returned tet " + std::to_string(t) + " with node index " +
                              std::to_string(v) + " out of range; this is a bug, please report it with the surface");
      }
      new_index[v] = 0;
    }
  }
  int used = 0;
  for (int& n : new_index)
    if (n == 0) n = used++;

  TetMesh mesh;
  mesh.nodes.resize(used, 3);
  for (int v = 0; v < out.numberofpoints; ++v)
    if (new_index[v] >= 0)
      for (int k = 0; k < 3; ++k) mesh.nodes(new_index[v], k) = out.pointlist[3 * v + k];
  mesh.tets.resize(out.numberoftetrahedra, 4);
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    for (int k = 0; k < 4; ++k) mesh.tets(t, k) = new_index[out.tetrahedronlist[corners * t + k] - first];
    const Eigen::Vector3d p0 = mesh.nodes.row(mesh.tets(t, 0)).transpose();
    const double det = (mesh.nodes.row(mesh.tets(t, 1)).transpose() - p0)
                           .dot((mesh.nodes.row(mesh.tets(t, 2)).transpose() - p0)
                                    .cross(mesh.nodes.row(mesh.tets(t, 3)).transpose() - p0));
    if (det < 0) std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
  }
  return mesh;
}

}  // namespace sinew
