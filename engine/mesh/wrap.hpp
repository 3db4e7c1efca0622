#pragma once
// Repair into a solid: CGAL's 3D alpha wrapping (wrap.cpp, the only file that includes CGAL).
#include <atomic>
#include <string>

#include "common/result.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew {

// Repair into a solid (wrap.cpp, CGAL's 3D alpha wrapping): a watertight, manifold surface
// without self-intersections around any triangles (overlapping parts, crossing faces, holes,
// a soup), within a measured distance of them. For what the safe repairs cannot fix.
struct WrapOptions {
  // [m] gaps and holes narrower than this are closed over; 0: the bounding box diagonal / 100,
  // halved (twice at most) while the shape error is above max_error
  double alpha = 0.0;
  double offset = 0.0;   // [m] how far outside the surface the wrap runs; 0: alpha / 6
  bool compensate = true;  // move the wrap back inward by the offset (kept only if it stays a clean solid)
  // refused when the measured shape error is larger than this fraction of the diagonal (0: alpha + offset)
  double max_error = 0.02;
  int samples = 4000;              // points sampled on each surface (and as many of its vertices) for the distance
  long long max_vertices = 400000; // points the wrap may insert before it is refused (a larger alpha is coarser)
  const std::atomic<bool>* cancel = nullptr;  // set to true from another thread to stop (kCancelled)
};
struct WrapReport {
  int vertices_before = 0, triangles_before = 0;
  int vertices = 0, triangles = 0;   // of the wrap
  double diagonal = 0, alpha = 0, offset = 0;  // [m]
  bool compensated = false;          // moved back inward by the offset
  // the shape error, sampled both ways [m]: the wrap's points to the surface, the surface's
  // outside points to the wrap (faces inside another part are not its outside); distance is the larger
  double wrap_to_input = 0, input_to_wrap = 0, distance = 0;
  double inside_fraction = 0;        // of the surface's samples, inside the solid (overlaps) and left out
  double bound = 0;                  // [m] the distance accepted
  double seconds = 0;
  int attempts = 1;                  // wraps run (with alpha from the size)
  int halved = 0, doubled = 0;       // alpha halved (too far from the surface) or doubled (a thin shell through a hole)
  bool shell = false;                // it went in through a hole wider than any alpha tried: a thin shell
  std::string summary() const;
};
Result<SurfaceMesh> wrap_surface(const SurfaceMesh& surface, const WrapOptions& options = {},
                                 WrapReport* report = nullptr);
// what the safe repairs cannot fix and the wrap can: crossing triangles, holes, non-manifold
// edges, or several parts (which overlap, or float apart); "" if none
std::string needs_wrap(const SurfaceReport& report);

}  // namespace sinew
