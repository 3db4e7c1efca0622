// Repair into a solid: CGAL's 3D alpha wrapping (CGAL 5.5, header-only, Debian's
// libcgal-dev) puts a watertight, manifold, non-self-intersecting surface around any
// triangles: overlapping parts, crossing faces, holes, soups. It is the only file that
// includes CGAL: one translation unit takes about a minute to compile. The exact
// triangle-triangle test of the self-intersection search is here too, for CGAL's predicates.
//
// The wrap runs `offset` outside the input; it is moved back inward by the offset when
// that keeps it clean, and the distance between the two surfaces is measured by sampling
// both (a two-sided Hausdorff distance; the input's faces that lie inside the solid, the
// overlapping parts of crossing pieces, are not part of its outside and are left out).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include "mesh/self_intersection.hpp"
#include "mesh/wrap.hpp"

namespace sinew {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Mesh = CGAL::Surface_mesh<Point>;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

struct Stopped {
  ErrorCode code;
  std::string why;
};

// called by the wrapper for every facet it treats and every point it inserts: the cancel
// flag and the size cap stop it there (an exception unwinds the wrapper's own objects)
struct CancelVisitor : CGAL::Alpha_wraps_3::internal::Wrapping_default_visitor {
  const std::atomic<bool>* cancel = nullptr;
  long long max_points = 0;
  long long points = 0;
  long long facets = 0;
  template <typename W, typename G>
  void before_facet_treatment(const W&, const G&) {
    if (cancel && (++facets & 1023) == 0 && cancel->load()) throw Stopped{ErrorCode::kCancelled, "cancelled"};
  }
  template <typename W, typename P>
  void before_Steiner_point_insertion(const W&, const P&) {
    if (max_points > 0 && ++points > max_points)
      throw Stopped{ErrorCode::kMeshing, "the wrap needs more than " + std::to_string(max_points) +
                                             " points at this alpha; give a larger alpha (a coarser wrap)"};
  }
};

std::vector<Triangle> triangles_of(const SurfaceMesh& s) {
  std::vector<Triangle> out;
  out.reserve(static_cast<size_t>(s.triangles.rows()));
  auto p = [&s](int v) { return Point(s.vertices(v, 0), s.vertices(v, 1), s.vertices(v, 2)); };
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
    const Triangle t(p(s.triangles(f, 0)), p(s.triangles(f, 1)), p(s.triangles(f, 2)));
    if (!t.is_degenerate()) out.push_back(t);
  }
  return out;
}

// points on a surface with their (unit) normals: its vertices (at most `count`, a random
// subset) and `count` more spread over it by area
struct Sample {
  Eigen::Vector3d p, n;
};
std::vector<Sample> sample_surface(const SurfaceMesh& s, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Sample> out;
  const int nv = static_cast<int>(s.vertices.rows());
  RowMatrixX3d vertex_normals = RowMatrixX3d::Zero(nv, 3);
  std::vector<double> cumulative;
  double total = 0;
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.triangles(f, 0)), b = s.vertices.row(s.triangles(f, 1)),
                          c = s.vertices.row(s.triangles(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) vertex_normals.row(s.triangles(f, k)) += n.transpose();
    total += 0.5 * n.norm();
    cumulative.push_back(total);
  }
  const auto vertex = [&](int i) {
    return Sample{s.vertices.row(i).transpose(), vertex_normals.row(i).transpose().normalized()};
  };
  if (nv <= count) {
    for (int i = 0; i < nv; ++i) out.push_back(vertex(i));
  } else {
    std::uniform_int_distribution<int> pick(0, nv - 1);
    for (int i = 0; i < count; ++i) out.push_back(vertex(pick(rng)));
  }
  if (!(total > 0)) return out;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const auto f = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin();
    const Eigen::Index t = std::min<Eigen::Index>(f, s.triangles.rows() - 1);
    double r1 = u(rng), r2 = u(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Eigen::Vector3d a = s.vertices.row(s.triangles(t, 0)), b = s.vertices.row(s.triangles(t, 1)),
                          c = s.vertices.row(s.triangles(t, 2));
    out.push_back({a + r1 * (b - a) + r2 * (c - a), (b - a).cross(c - a).normalized()});
  }
  return out;
}

// the generalized winding number of a surface at p (Jacobson et al. 2013): 0 outside, 1
// inside a closed part. Just outside a face it is about 0 on the body's outside and about 1
// on a face that lies inside another part.
double winding_number(const SurfaceMesh& s, const Eigen::Vector3d& p) {
  double sum = 0;
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.triangles(f, 0)).transpose() - p,
                          b = s.vertices.row(s.triangles(f, 1)).transpose() - p,
                          c = s.vertices.row(s.triangles(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(det, den);  // the solid angle (Van Oosterom and Strackee)
  }
  return sum / (4.0 * 3.14159265358979323846);
}

double farthest(const std::vector<Sample>& samples, const Tree& tree) {
  double worst = 0;
  for (const auto& s : samples) worst = std::max(worst, tree.squared_distance(Point(s.p.x(), s.p.y(), s.p.z())));
  return std::sqrt(worst);
}

SurfaceMesh to_surface(const Mesh& m) {
  SurfaceMesh s;
  s.vertices.resize(static_cast<Eigen::Index>(m.number_of_vertices()), 3);
  std::vector<int> index(m.num_vertices(), -1);
  int n = 0;
  for (const auto v : m.vertices()) {
    const Point& p = m.point(v);
    index[static_cast<size_t>(v.idx())] = n;
    s.vertices.row(n++) << p.x(), p.y(), p.z();
  }
  s.triangles.resize(static_cast<Eigen::Index>(m.number_of_faces()), 3);
  int f = 0;
  for (const auto face : m.faces()) {
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(m.halfedge(face), m)) {
      if (k < 3) s.triangles(f, k) = index[static_cast<size_t>(v.idx())];
      ++k;
    }
    if (k == 3) ++f;
  }
  s.triangles.conservativeResize(f, 3);
  return s;
}

// the surface moved `distance` along its (area-weighted) vertex normals: inward for a
// positive distance on an outward surface
SurfaceMesh moved_along_normals(const SurfaceMesh& s, double distance) {
  RowMatrixX3d normals = RowMatrixX3d::Zero(s.vertices.rows(), 3);
  for (Eigen::Index f = 0; f < s.triangles.rows(); ++f) {
    const Eigen::RowVector3d a = s.vertices.row(s.triangles(f, 0)), b = s.vertices.row(s.triangles(f, 1)),
                             c = s.vertices.row(s.triangles(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) normals.row(s.triangles(f, k)) += n;
  }
  SurfaceMesh out = s;
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) {
    const double len = normals.row(i).norm();
    if (len > 0) out.vertices.row(i) -= distance * normals.row(i) / len;
  }
  return out;
}

// "" for one clean closed solid, else what it is not
std::string not_clean(const SurfaceMesh& s) {
  const SurfaceReport r = analyze_surface(s);
  if (r.components > 1)
    return std::to_string(r.components) + " separate parts: the surface's parts lie farther apart than alpha; join "
                                          "them in your mesh tool or give a larger alpha";
  if (!r.closed || r.inconsistent_edges > 0 || r.degenerate_triangles > 0 || !r.outward || r.zero_volume)
    return "not a clean closed surface";
  if (!r.self_intersections_checked) return "its self-intersection check ran out of budget";
  if (r.self_intersections > 0) return std::to_string(r.self_intersections) + " pairs of crossing triangles";
  return "";
}
bool clean_solid(const SurfaceMesh& s) { return not_clean(s).empty(); }

std::string mm(double metres) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f mm", metres * 1000.0);
  return buf;
}

std::string percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * v);
  return buf;
}

}  // namespace

namespace detail {

bool triangles_intersect(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& a2,
                         const Eigen::Vector3d& b0, const Eigen::Vector3d& b1, const Eigen::Vector3d& b2) {
  const auto p = [](const Eigen::Vector3d& v) { return Point(v.x(), v.y(), v.z()); };
  const Triangle a(p(a0), p(a1), p(a2)), b(p(b0), p(b1), p(b2));
  if (a.is_degenerate() || b.is_degenerate()) return false;
  return CGAL::do_intersect(a, b);
}

}  // namespace detail

namespace {

// one wrap at the options' alpha and offset (0: from the size); too_far says it was refused
// for its shape error
// over_holes: alpha was raised to close a hole, whose cap is far from the surface by
// construction (the missing part is unknown): only the surface's distance to the wrap counts
Result<SurfaceMesh> wrap_once(const SurfaceMesh& surface, const WrapOptions& options, WrapReport* report_out,
                              bool* too_far, bool over_holes) {
  const auto start = std::chrono::steady_clock::now();
  WrapReport rep;
  rep.vertices_before = static_cast<int>(surface.vertices.rows());
  rep.triangles_before = static_cast<int>(surface.triangles.rows());
  if (surface.triangles.rows() == 0 || surface.vertices.rows() < 3)
    return Error::invalid("wrap: the surface has no triangles to wrap");
  if (!surface.vertices.allFinite()) return Error::invalid("wrap: the surface has NaN or infinite vertices");
  for (Eigen::Index f = 0; f < surface.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (surface.triangles(f, k) < 0 || surface.triangles(f, k) >= surface.vertices.rows())
        return Error::invalid("wrap: triangle " + std::to_string(f) + " refers to a missing vertex");
  if (!(std::isfinite(options.alpha) && options.alpha >= 0) || !(std::isfinite(options.offset) && options.offset >= 0))
    return Error::invalid("wrap: alpha and offset must be 0 (chosen from the size) or positive lengths in metres");
  const Eigen::Vector3d lo = surface.vertices.colwise().minCoeff().transpose(),
                        hi = surface.vertices.colwise().maxCoeff().transpose();
  rep.diagonal = (hi - lo).norm();
  if (!(rep.diagonal > 0)) return Error::invalid("wrap: the surface has no extent");
  rep.alpha = options.alpha > 0 ? options.alpha : rep.diagonal / 100.0;
  rep.offset = options.offset > 0 ? options.offset : rep.alpha / 6.0;
  rep.bound = options.max_error > 0 ? options.max_error * rep.diagonal : rep.alpha + rep.offset;

  std::vector<Point> points;
  points.reserve(static_cast<size_t>(surface.vertices.rows()));
  for (Eigen::Index i = 0; i < surface.vertices.rows(); ++i)
    points.emplace_back(surface.vertices(i, 0), surface.vertices(i, 1), surface.vertices(i, 2));
  std::vector<std::array<size_t, 3>> faces;
  faces.reserve(static_cast<size_t>(surface.triangles.rows()));
  for (Eigen::Index f = 0; f < surface.triangles.rows(); ++f) {
    const int a = surface.triangles(f, 0), b = surface.triangles(f, 1), c = surface.triangles(f, 2);
    if (a != b && b != c && a != c) faces.push_back({size_t(a), size_t(b), size_t(c)});
  }
  if (faces.empty()) return Error::invalid("wrap: every triangle of the surface is degenerate");

  Mesh wrapped;
  CancelVisitor visitor;
  visitor.cancel = options.cancel;
  visitor.max_points = options.max_vertices;
  try {
    CGAL::alpha_wrap_3(points, faces, rep.alpha, rep.offset, wrapped, CGAL::parameters::default_values(),
                       CGAL::parameters::visitor(visitor));
  } catch (const Stopped& s) {
    return Error{s.code, "wrap: " + s.why};
  } catch (const std::bad_alloc&) {
    return Error::meshing("wrap: out of memory at alpha " + mm(rep.alpha) + "; give a larger alpha");
  } catch (const std::exception& e) {
    return Error::meshing(std::string("wrap: CGAL's alpha wrapping failed (") + e.what() + ")");
  }
  if (options.cancel && options.cancel->load()) return Error{ErrorCode::kCancelled, "wrap: cancelled"};
  SurfaceMesh out = to_surface(wrapped);
  if (out.triangles.rows() == 0)
    return Error::meshing("wrap: the alpha wrap came out empty (alpha " + mm(rep.alpha) + "); give a smaller alpha");
  if (analyze_surface(out, SurfaceCheckOptions{false}).signed_volume < 0) out.triangles.col(1).swap(out.triangles.col(2));
  if (const std::string why = not_clean(out); !why.empty()) {
    return Error::meshing("wrap: the alpha wrap (" + std::to_string(out.vertices.rows()) + " vertices, alpha " +
                          mm(rep.alpha) + ") is not one clean solid: " + why);
  }

  const std::vector<Triangle> in_triangles = triangles_of(surface);
  Tree in_tree(in_triangles.begin(), in_triangles.end());
  in_tree.accelerate_distance_queries();
  // back inward by the offset, kept only if it stays a clean solid: each vertex towards its
  // closest point of the surface (along the vertex normal, an inner crease grew spikes), at most
  // the offset; then, if that folds it, along the normals
  if (options.compensate) {
    SurfaceMesh back = out;
    for (Eigen::Index i = 0; i < back.vertices.rows(); ++i) {
      const Point q(out.vertices(i, 0), out.vertices(i, 1), out.vertices(i, 2));
      const Point c = in_tree.closest_point(q);
      const Eigen::Vector3d d(c.x() - q.x(), c.y() - q.y(), c.z() - q.z());
      const double len = d.norm();
      if (len > 0) back.vertices.row(i) += (std::min(len, rep.offset) / len) * d.transpose();
    }
    if (!clean_solid(back)) back = moved_along_normals(out, rep.offset);
    if (clean_solid(back)) {
      out = std::move(back);
      rep.compensated = true;
    }
  }

  // the distance both ways, sampled
  const std::vector<Triangle> out_triangles = triangles_of(out);
  Tree out_tree(out_triangles.begin(), out_triangles.end());
  out_tree.accelerate_distance_queries();
  const int samples = std::max(100, options.samples);
  rep.wrap_to_input = farthest(sample_surface(out, samples, 1), in_tree);
  const std::vector<Sample> in_samples = sample_surface(surface, samples, 2);
  // the input's own outside only: faces inside another part (the winding number just
  // outside them near 1 or more) were never the body's surface. An inconsistently oriented
  // input has no meaningful winding number, so all of it counts.
  const SurfaceReport in_report = analyze_surface(surface, SurfaceCheckOptions{false});
  // Only the samples far from the wrap can set the distance, so only they are looked at.
  const bool oriented = in_report.inconsistent_edges == 0;
  const double near = 2.0 * rep.offset;
  int inside = 0;
  const double step = 0.01 * rep.offset;  // off the face, to its outside
  for (const auto& [p, n] : in_samples) {
    const double d = std::sqrt(out_tree.squared_distance(Point(p.x(), p.y(), p.z())));
    if (d > near && oriented && n.allFinite() && std::abs(winding_number(surface, p + step * n)) >= 0.5) {
      ++inside;
      continue;
    }
    rep.input_to_wrap = std::max(rep.input_to_wrap, d);
  }
  rep.inside_fraction = double(inside) / double(std::max<size_t>(1, in_samples.size()));
  rep.distance = over_holes ? rep.input_to_wrap : std::max(rep.wrap_to_input, rep.input_to_wrap);
  rep.vertices = static_cast<int>(out.vertices.rows());
  rep.triangles = static_cast<int>(out.triangles.rows());
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report_out) *report_out = rep;
  if (rep.distance > rep.bound) {
    *too_far = true;
    return Error::meshing("wrap: the wrapped surface is " + mm(rep.distance) + " (" +
                          percent(rep.distance / rep.diagonal) + " of the size) from the surface, more than the " +
                          mm(rep.bound) + " accepted: it fills a gap or cavity narrower than alpha (" + mm(rep.alpha) +
                          "); give a smaller alpha, or close it in your mesh tool");
  }
  return out;
}

}  // namespace

Result<SurfaceMesh> wrap_surface(const SurfaceMesh& surface, const WrapOptions& options, WrapReport* report_out) {
  // with alpha from the size: halved (twice at most) while the wrap fills a gap or cavity too
  // far from the surface; doubled (four times at most) while it goes in through a hole wider
  // than alpha and comes out a thin shell (less than half the volume the open surface holds)
  WrapOptions o = options;
  double elapsed = 0;
  const SurfaceReport in = analyze_surface(surface, SurfaceCheckOptions{false});
  const double held = in.open_edges > 0 && in.inconsistent_edges == 0 ? std::abs(in.signed_volume) : 0.0;
  int halved = 0, doubled = 0;
  Result<SurfaceMesh> shell = Error::meshing("wrap: no attempt");
  WrapReport shell_report;
  for (int attempt = 1;; ++attempt) {
    bool too_far = false;
    WrapReport rep;
    Result<SurfaceMesh> r = wrap_once(surface, o, &rep, &too_far, doubled > 0);
    elapsed += rep.seconds;
    rep.seconds = elapsed;
    rep.attempts = attempt;
    rep.halved = halved;
    rep.doubled = doubled;
    if (report_out) *report_out = rep;
    if (options.alpha > 0) return r;
    const bool thin = r && held > 0 && analyze_surface(*r, SurfaceCheckOptions{false}).signed_volume < 0.5 * held;
    if (thin && halved == 0 && doubled < 4) {
      if (doubled == 0) shell = std::move(r), shell_report = rep;
      o.alpha = 2.0 * rep.alpha;
      o.offset = rep.offset;  // as close to the surface as before: only the hole is to be closed
      ++doubled;
      continue;
    } else if (too_far && doubled == 0 && halved < 2) {
      o.alpha = 0.5 * rep.alpha;
      ++halved;
    } else {
      // a larger alpha that never closed the hole or went too far: the first wrap, said as it is
      if (doubled > 0 && (!r || thin) && shell) {
        shell_report.seconds = elapsed;
        shell_report.attempts = attempt;
        shell_report.shell = true;
        if (report_out) *report_out = shell_report;
        return shell;
      }
      return r;
    }
    if (options.offset <= 0) o.offset = o.alpha / 6.0;
  }
}

std::string WrapReport::summary() const {
  std::string s = "wrapped into a solid (CGAL alpha wrap, alpha " + mm(alpha) + ", offset " + mm(offset) + ") in ";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f s", seconds);
  s += buf;
  s += ": " + std::to_string(vertices_before) + " -> " + std::to_string(vertices) + " vertices, closed, manifold, " +
       "no self-intersections";
  if (halved > 0) s += " (alpha halved " + std::to_string(halved) + (halved == 1 ? " time" : " times") +
                      ": a coarser wrap filled a gap or cavity too far from the surface)";
  if (doubled > 0 && !shell)
    s += " (alpha doubled " + std::to_string(doubled) + (doubled == 1 ? " time" : " times") +
         ": a finer wrap went in through a hole and came out a thin shell; the caps over the holes, up to " +
         mm(wrap_to_input) + " from the surface's rims, are not counted in the shape error)";
  if (shell) s += " (it went in through a hole wider than alpha: a thin shell, not a solid; close the hole in your mesh tool)";
  s += "\n";
  s += "shape error: at most " + mm(distance) + " (" + percent(diagonal > 0 ? distance / diagonal : 0) +
       " of the " + mm(diagonal) + " diagonal; wrap to surface " + mm(wrap_to_input) + ", surface to wrap " +
       mm(input_to_wrap) + "), accepted up to " + mm(bound) + "\n";
  if (inside_fraction > 0)
    s += "the overlapping parts' " + percent(inside_fraction) + " of the surface that lay inside the solid is gone\n";
  s += compensated ? "moved back inward by the offset: the body keeps its size\n"
                   : "not moved back inward (that would fold it): the body is about " + mm(offset) +
                         " larger all round\n";
  return s;
}

}  // namespace sinew
