// Tetrahedralization with the TetGen 1.5 library, guarded: the input surface is
// validated first, TetGen runs in a child process (isolate.hpp) so that its crashes,
// aborts and endless loops become errors, its error codes become readable reasons,
// and the output is checked and cleaned up (positive orientation, no unused nodes).
// One file, read whole: the guard around TetGen (validate, switch choice under a node budget,
// the child process, the error codes, the output checks) is one sequence of fallbacks.
#include <chrono>
#include <climits>
#include <limits>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mesh/mesh_io.hpp"
#include "mesh/tetrahedralize_detail.hpp"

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

std::string number(double v) { return format_number(v); }

std::mutex& tetgen_mutex() {
  static std::mutex m;  // TetGen keeps global state (exact predicates); one call at a time
  return m;
}

// what TetGen produced, compacted to the used nodes (orientation is fixed by the parent)
struct TetgenOutcome {
  TetMesh mesh;
  int code = 0;          // TetGen error code; 0: none, -1: another failure
  std::string message;   // set with code != 0
};

// runs the TetGen library in this process; the body of the guarded child
TetgenOutcome run_tetgen(const SurfaceMesh& surface, bool flip, const std::string& switches) {
  TetgenOutcome result;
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

  std::string sw = switches;
  try {
    ::tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {
    result.code = code;
    result.message = tetgen_reason(code);
    return result;
  } catch (const std::bad_alloc&) {
    result.code = 1;
    result.message = tetgen_reason(1);
    return result;
  } catch (...) {
    result.code = -1;
    result.message = "TetGen failed with an unexpected exception";
    return result;
  }
  if (out.numberoftetrahedra <= 0 || out.tetrahedronlist == nullptr || out.pointlist == nullptr) {
    result.code = -1;
    result.message = "TetGen produced no tetrahedra from " + std::to_string(surface.triangles.rows()) +
                     " triangles; the surface probably does not enclose a solid (check it for holes)";
    return result;
  }
  const int corners = out.numberofcorners;
  const int first = out.firstnumber;

  // keep used nodes only, in TetGen's order
  std::vector<int> new_index(static_cast<size_t>(out.numberofpoints), -1);
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    for (int k = 0; k < 4; ++k) {
      const int v = out.tetrahedronlist[corners * t + k] - first;
      if (v < 0 || v >= out.numberofpoints) {
        result.code = -1;
        result.message = "TetGen returned tet " + std::to_string(t) + " with node index " + std::to_string(v) +
                         " out of range; this is a bug, please report it with the surface";
        return result;
      }
      new_index[v] = 0;
    }
  }
  int used = 0;
  for (int& n : new_index)
    if (n == 0) n = used++;

  TetMesh& mesh = result.mesh;
  mesh.nodes.resize(used, 3);
  for (int v = 0; v < out.numberofpoints; ++v)
    if (new_index[v] >= 0)
      for (int k = 0; k < 3; ++k) mesh.nodes(new_index[v], k) = out.pointlist[3 * v + k];
  mesh.tets.resize(out.numberoftetrahedra, 4);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int k = 0; k < 4; ++k) mesh.tets(t, k) = new_index[out.tetrahedronlist[corners * t + k] - first];
  return result;
}

constexpr uint8_t kReplyMesh = 1, kReplyError = 2;

// reads the child's reply; every count and size is checked against the bytes that arrived
Result<TetgenOutcome> decode_tet_reply(const std::string& payload) {
  const auto bad = [](const std::string& why) {
    return Error::meshing("tetrahedralize: the TetGen process sent an unreadable reply (" + why +
                          "); retry, and report it if it happens again");
  };
  ReplyReader r(payload);
  uint8_t kind = 0;
  if (!r.u8(kind)) return bad("empty");
  TetgenOutcome o;
  if (kind == kReplyError) {
    int64_t code = 0;
    if (!r.i64(code) || code < INT_MIN || code > INT_MAX || !r.str(o.message, 1 << 20) || !r.at_end())
      return bad("truncated error");
    o.code = code == 0 ? -1 : static_cast<int>(code);
    return o;
  }
  if (kind != kReplyMesh) return bad("unknown kind " + std::to_string(kind));
  int64_t nodes = 0, tets = 0;
  if (!r.i64(nodes) || !r.i64(tets)) return bad("truncated header");
  if (nodes < 0 || tets < 0 || nodes > INT_MAX || tets > INT_MAX) return bad("negative or huge counts");
  const uint64_t need = static_cast<uint64_t>(nodes) * 3 * sizeof(double) + static_cast<uint64_t>(tets) * 4 * sizeof(int);
  if (need != r.remaining()) {
    return bad(std::to_string(nodes) + " nodes and " + std::to_string(tets) + " tets need " + std::to_string(need) +
               " bytes, " + std::to_string(r.remaining()) + " arrived");
  }
  o.mesh.nodes.resize(nodes, 3);
  o.mesh.tets.resize(tets, 4);
  if (!r.raw(o.mesh.nodes.data(), static_cast<size_t>(nodes) * 3 * sizeof(double)) ||
      !r.raw(o.mesh.tets.data(), static_cast<size_t>(tets) * 4 * sizeof(int)))
    return bad("truncated arrays");
  return o;
}

// the refusals that need no TetGen: options, size, topology, volume, self-intersections
Status check_input(const SurfaceMesh& surface, const TetrahedralizeOptions& options, const SurfaceReport& report) {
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
    if (report.degenerate_triangles > 0 || report.inconsistent_edges > 0)
      m += "; repair_surface (sinew mesh --repair) fixes degenerate faces and orientation";
    return Error::meshing(m);
  }
  const double diagonal = (report.bbox_max - report.bbox_min).norm();
  if (!(std::abs(report.signed_volume) > 1e-12 * diagonal * diagonal * diagonal)) {
    return Error::meshing("tetrahedralize: the closed surface encloses no volume (" + number(report.signed_volume) +
                          " m^3 for a " + number(diagonal) + " m bounding box diagonal); it is flat or folded onto "
                          "itself, check the export");
  }
  if (report.self_intersections > 0) {
    return Error::meshing("tetrahedralize: the surface intersects itself (" +
                          std::to_string(report.self_intersections) + (report.self_intersections_capped ? "+" : "") +
                          " pairs of crossing triangles, first between triangles " +
                          std::to_string(report.first_intersection[0]) + " and " +
                          std::to_string(report.first_intersection[1]) +
                          "); union the overlapping parts into one solid or repair the self-intersections in your "
                          "mesh tool");
  }
  (void)options;
  return ok_status();
}

// TetGen's switches: p (a piecewise linear complex), z (zero-based), q ratio[/min dihedral],
// a volume, Y (keep the surface), Q (quiet)
std::string switches_of(const TetrahedralizeOptions& o) {
  std::string s("pzq");
  s += number(o.max_radius_edge_ratio);
  if (o.min_dihedral_deg > 0.0) s.append("/").append(number(o.min_dihedral_deg));
  if (o.max_volume > 0.0) s.append("a").append(number(o.max_volume));
  if (o.keep_surface) s += 'Y';
  s += 'Q';
  return s;
}

Result<TetMesh> tetrahedralize_impl(const SurfaceMesh& surface, const TetrahedralizeOptions& options,
                                    const ChildBody* child_override) {
  if (!(std::isfinite(options.max_radius_edge_ratio) && options.max_radius_edge_ratio >= 1.0)) {
    return Error::invalid("tetrahedralize: max_radius_edge_ratio " + number(options.max_radius_edge_ratio) +
                          " must be at least 1.0 (1.414 is a good default; smaller values may never finish)");
  }
  if (!(std::isfinite(options.max_volume) && options.max_volume >= 0.0)) {
    return Error::invalid("tetrahedralize: max_volume " + number(options.max_volume) +
                          " must be 0 (no bound) or a positive volume in m^3");
  }
  if (!(std::isfinite(options.time_limit_s) && options.time_limit_s >= 0.0)) {
    return Error::invalid("tetrahedralize: time_limit_s " + number(options.time_limit_s) +
                          " must be 0 (no cap) or a positive number of seconds");
  }
  // the size cap comes before any work on the surface
  if (options.max_faces > 0 && surface.triangles.rows() > options.max_faces) {
    return Error::invalid("tetrahedralize: the surface has " + std::to_string(surface.triangles.rows()) +
                          " triangles, more than the limit of " + std::to_string(options.max_faces) +
                          "; decimate it in a mesh tool (MeshLab, Blender: Decimate) to a few thousand "
                          "triangles, which is plenty for a soft robot body, or raise max_faces");
  }

  const SurfaceReport report = analyze_surface(surface);
  if (Status s = check_input(surface, options, report); !s) return s.error();
  const bool flip = report.signed_volume < 0.0;  // inside out: mesh the reversed surface

  if (!(std::isfinite(options.min_dihedral_deg) && options.min_dihedral_deg >= 0.0 && options.min_dihedral_deg <= 30.0)) {
    return Error::invalid("tetrahedralize: min_dihedral_deg " + number(options.min_dihedral_deg) +
                          " must be between 0 (no bound) and 30 degrees (larger bounds may never finish)");
  }
  const std::string switches = switches_of(options);
  const std::string where = "tetrahedralize (TetGen -" + switches + ", " + std::to_string(report.triangles) +
                            " triangles)";

  TetgenOutcome outcome;
  if (!options.isolate) {
    std::lock_guard<std::mutex> lock(tetgen_mutex());
    outcome = run_tetgen(surface, flip, switches);
  } else {
    // the child runs TetGen and sends the mesh or its error code back
    const ChildBody tetgen_child = [&](int fd) {
      TetgenOutcome o = run_tetgen(surface, flip, switches);
      const std::string reply = o.code != 0 ? detail::encode_tet_error(o.code, o.message)
                                            : detail::encode_tet_reply(o.mesh);
      write_reply(fd, reply);
    };
    IsolateOptions iso;
    iso.time_limit_s = options.time_limit_s;
    iso.cancel = options.cancel;
    iso.what = "TetGen";
    Result<std::string> payload = run_isolated(child_override ? *child_override : tetgen_child, iso);
    if (!payload) return Error{payload.error().code, where + ": " + payload.error().message};
    Result<TetgenOutcome> decoded = decode_tet_reply(*payload);
    if (!decoded) return decoded.error();
    outcome = std::move(decoded.value());
  }
  if (outcome.code != 0) return Error::meshing(where + " failed: " + outcome.message);

  // check what came back (from another process it is untrusted) and orient every tet positively
  TetMesh& mesh = outcome.mesh;
  if (mesh.tets.rows() == 0) return Error::meshing(where + ": TetGen produced no tetrahedra");
  if (!mesh.nodes.allFinite()) return Error::meshing(where + ": TetGen returned NaN or infinite node positions");
  const int n = static_cast<int>(mesh.nodes.rows());
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    for (int k = 0; k < 4; ++k) {
      if (mesh.tets(t, k) < 0 || mesh.tets(t, k) >= n) {
        return Error::meshing(where + ": tet " + std::to_string(t) + " refers to node " +
                              std::to_string(mesh.tets(t, k)) + " of " + std::to_string(n) +
                              "; this is a bug, please report it with the surface");
      }
    }
    const Eigen::Vector3d p0 = mesh.nodes.row(mesh.tets(t, 0)).transpose();
    const double det = (mesh.nodes.row(mesh.tets(t, 1)).transpose() - p0)
                           .dot((mesh.nodes.row(mesh.tets(t, 2)).transpose() - p0)
                                    .cross(mesh.nodes.row(mesh.tets(t, 3)).transpose() - p0));
    if (det < 0) std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
    if (det == 0) {
      return Error::meshing(where + ": TetGen returned a flat tet (" + std::to_string(t) +
                            "); try a different max_radius_edge_ratio or remesh the surface");
    }
  }
  return std::move(mesh);
}

}  // namespace

namespace detail {

std::string encode_tet_reply(const TetMesh& mesh) {
  ReplyWriter w;
  w.u8(kReplyMesh);
  w.i64(mesh.nodes.rows());
  w.i64(mesh.tets.rows());
  w.raw(mesh.nodes.data(), static_cast<size_t>(mesh.nodes.size()) * sizeof(double));
  w.raw(mesh.tets.data(), static_cast<size_t>(mesh.tets.size()) * sizeof(int));
  return w.bytes();
}

std::string encode_tet_error(int tetgen_code, const std::string& message) {
  ReplyWriter w;
  w.u8(kReplyError);
  w.i64(tetgen_code);
  w.str(message);
  return w.bytes();
}

Result<TetMesh> tetrahedralize_with_child(const SurfaceMesh& surface, const TetrahedralizeOptions& options,
                                          const ChildBody& child_body) {
  return tetrahedralize_impl(surface, options, &child_body);
}

}  // namespace detail

std::string TetrahedralizeReport::summary() const {
  std::string s;
  if (simplified_vertices != surface_vertices) {
    s += "surface simplified from " + std::to_string(surface_vertices) + " to " + std::to_string(simplified_vertices) +
         " vertices and relaxed";
    if (kept_for_crossings > 0)
      s += " (" + std::to_string(kept_for_crossings) + " vertices kept where collapsing them crossed the surface)";
    s += "; ";
  }
  s += "TetGen -" + switches;
  if (attempts > 1) s += " (" + std::to_string(attempts) + " tries to meet the node budget)";
  return s;
}


Result<TetMesh> tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeOptions& options,
                               TetrahedralizeReport* report) {
  TetrahedralizeReport rep;
  rep.surface_vertices = rep.simplified_vertices = static_cast<int>(surface.vertices.rows());
  auto done = [&](Result<TetMesh> r, const TetrahedralizeOptions& used) {
    rep.switches = switches_of(used);
    if (report) *report = rep;
    return r;
  };
  if (options.max_nodes <= 0) {
    rep.attempts = 1;
    return done(tetrahedralize_impl(surface, options, nullptr), options);
  }
  if (options.max_nodes < 8)
    return Error::invalid("tetrahedralize: a node budget of " + std::to_string(options.max_nodes) +
                          " is too small for a body; give at least a few hundred");
  const int budget = options.max_nodes;
  const int near = (budget * 17 + 19) / 20;  // "near the budget": at least 85% of it
  const int aim = (near + budget) / 2;
  const auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  const Error cancel_error{ErrorCode::kCancelled, "tetrahedralize: cancelled"};

  // the best mesh within the budget (the most nodes), and the smallest one over it (for the refusal)
  Result<TetMesh> best = Error::meshing("tetrahedralize: no attempt");
  TetrahedralizeOptions best_options = options;
  int best_nodes = -1, fewest_over = INT_MAX, fewest_over_surface = 0;
  int input_kept = 0;  // of the surface being tried: vertices the simplifier kept around crossings
  const auto attempt = [&](const SurfaceMesh& input, const TetrahedralizeOptions& o) -> Result<int> {
    ++rep.attempts;
    Result<TetMesh> r = tetrahedralize_impl(input, o, nullptr);
    if (!r) return r.error();
    const int nodes = static_cast<int>(r->nodes.rows());
    if (nodes <= budget && nodes > best_nodes) {
      best_nodes = nodes;
      best = std::move(r);
      best_options = o;
      rep.simplified_vertices = static_cast<int>(input.vertices.rows());
      rep.kept_for_crossings = input_kept;
    } else if (nodes > budget && nodes < fewest_over) {
      fewest_over = nodes;
      fewest_over_surface = static_cast<int>(input.vertices.rows());
    }
    return nodes;
  };

  // The surface takes about half the budget: a finer one is simplified (quadric edge
  // collapse), then relaxed into well shaped triangles, and kept as it is by TetGen (-Y),
  // so the budget is not spent refining the boundary. A surface that is still too fine
  // for the budget is simplified further; then the inside is filled up towards the budget
  // by the volume bound: nodes grow about linearly in 1 / (volume bound), which the search
  // below interpolates.
  int surface_budget = std::max(8, budget / 2);
  TetrahedralizeOptions base = options;
  base.max_nodes = 0;
  for (int round = 0; round < 6; ++round) {
    if (cancelled()) return done(cancel_error, base);
    SurfaceMesh input = surface;
    TetrahedralizeOptions o = base;
    input_kept = 0;
    if (surface.vertices.rows() > surface_budget) {
      SimplifyReport simp;
      input = simplify_surface(surface, surface_budget, &simp);
      if (cancelled()) return done(cancel_error, base);
      if (simp.crossing) {
        // the input's own crossings are refused as they are
        const SurfaceReport in = analyze_surface(surface);
        if (Status st = check_input(surface, o, in); !st) return done(st.error(), o);
      }
      if (simp.crossing && round < 5) {
        // simplified this far it crosses itself even keeping vertices around the crossings: less
        surface_budget = std::min(static_cast<int>(surface.vertices.rows()), static_cast<int>(1.3 * surface_budget) + 1);
        continue;
      }
      if (simp.crossing) {
        // say what the budget did
        return done(Error::meshing("tetrahedralize: simplifying the surface from " +
                                   std::to_string(simp.vertices_before) + " to " + std::to_string(simp.vertices_after) +
                                   " vertices for a budget of " + std::to_string(budget) +
                                   " nodes makes it cross itself, even keeping " +
                                   std::to_string(simp.kept_for_crossings) +
                                   " vertices around the crossings; give a larger budget, or repair it into a solid "
                                   "(mesh --repair) first"),
                    o);
      }
      input_kept = simp.kept_for_crossings;
      input = relax_surface(input, surface, 10);
      o.keep_surface = true;
    }
    const double volume = std::abs(analyze_surface(input, SurfaceCheckOptions{false}).signed_volume);
    // the coarsest mesh at this quality: no volume bound (or the one asked for)
    // a simplified surface TetGen's quality refinement cannot finish (it loops on a sharp
    // angle it may not split) is stopped early and tried again coarser and looser
    const bool simplified = input.vertices.rows() < surface.vertices.rows();
    if (simplified) o.time_limit_s = options.time_limit_s > 0 ? std::min(options.time_limit_s, 20.0) : 20.0;
    const auto started = std::chrono::steady_clock::now();
    Result<int> n0 = attempt(input, o);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!n0 && simplified && !cancelled() && took >= 0.95 * o.time_limit_s && round < 5) {
      surface_budget = std::max(8, static_cast<int>(0.9 * surface_budget));
      base.max_radius_edge_ratio = std::min(4.0, base.max_radius_edge_ratio * 1.25);
      continue;
    }
    // TetGen refuses a simplified surface its own tolerances find crossing or too close to
    // itself: simplified less
    if (!n0 && simplified && !cancelled() && n0.error().code == ErrorCode::kMeshing && round < 5) {
      surface_budget = std::min(static_cast<int>(surface.vertices.rows()), static_cast<int>(1.3 * surface_budget) + 1);
      continue;
    }
    if (!n0) return done(n0.error(), o);  // an input error, a cancel or a time-out: other settings will not help
    if (*n0 > budget) {
      if (!o.keep_surface) {
        base.keep_surface = true;  // the boundary refined to the quality bound is too many nodes
      } else if (input.vertices.rows() > 8 && surface_budget > 8 && surface.vertices.rows() > 8) {
        // the surface and its quality refinement alone are over: a coarser surface
        surface_budget = std::max(8, static_cast<int>(std::min<Eigen::Index>(surface_budget, input.vertices.rows()) * 0.85 *
                                                      std::min(1.0, double(budget) / *n0)));
      } else if (base.max_radius_edge_ratio < 4.0) {
        base.max_radius_edge_ratio = std::min(4.0, base.max_radius_edge_ratio * 1.5);
      } else {
        break;
      }
      continue;
    }
    if (*n0 >= near || !(volume > 0)) return done(std::move(best), best_options);
    // fill the inside: x = 1 / (volume bound); x = 0 is no bound (or the one asked for)
    const double x_max = options.max_volume > 0 ? 1.0 / options.max_volume : std::numeric_limits<double>::infinity();
    double lo_x = options.max_volume > 0 ? 1.0 / options.max_volume : 0.0, lo_n = *n0;
    double hi_x = -1, hi_n = 0;
    // a first guess: TetGen adds about one node for every 9 bounds' worth of volume
    double x = lo_x + (aim - lo_n) / (0.11 * volume);
    for (int k = 0; k < 8; ++k) {
      if (cancelled()) return done(cancel_error, o);
      if (!(x > lo_x) || !std::isfinite(x) || x > x_max) break;
      TetrahedralizeOptions ox = o;
      ox.max_volume = 1.0 / x;
      Result<int> n = attempt(input, ox);
      if (!n) return done(n.error(), ox);
      if (*n >= near && *n <= budget) return done(std::move(best), best_options);
      if (*n < near) lo_x = x, lo_n = *n;
      else hi_x = x, hi_n = *n;
      if (hi_x > 0 && hi_n > lo_n) {
        x = lo_x + (aim - lo_n) * (hi_x - lo_x) / (hi_n - lo_n);  // between the two
      } else if (hi_x > 0) {
        x = 0.5 * (lo_x + hi_x);
      } else {
        const double slope = lo_x > 0 && lo_n > *n0 ? (lo_n - *n0) / lo_x : 0.0;
        x = slope > 0 ? lo_x + (aim - lo_n) / slope : 2 * lo_x;
      }
    }
    if (best_nodes > 0) return done(std::move(best), best_options);
    break;
  }
  if (best_nodes > 0) return done(std::move(best), best_options);
  return done(Error::meshing("tetrahedralize: the coarsest mesh of this surface has " +
                                 (fewest_over < INT_MAX ? std::to_string(fewest_over) : std::string("more")) +
                                 " nodes, more than the budget of " + std::to_string(budget) + " (from a surface of " +
                                 std::to_string(fewest_over_surface) +
                                 " vertices); raise the budget or simplify the surface in a mesh tool"),
              best_options);
}

}  // namespace sinew
