// libFuzzer target: surface analysis (topology, self-intersections on the grid) and
// repair on arbitrary geometry: the bytes are small-integer coordinates and indices,
// so coincident, collinear and crossing triangles are common.
#include <cstdint>
#include <cstdlib>

#include "mesh/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const int nv = 1 + data[0] % 32;
  const size_t coords = static_cast<size_t>(nv) * 3;
  if (size < 1 + coords) return 0;
  sinew::SurfaceMesh s;
  s.vertices.resize(nv, 3);
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) s.vertices(i, k) = static_cast<double>(data[1 + 3 * i + k] % 8) * 0.25;
  const size_t rest = size - 1 - coords;
  const int nf = static_cast<int>(rest / 3);
  s.triangles.resize(nf, 3);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint8_t b = data[1 + coords + 3 * f + k];
      // mostly valid indices, sometimes out of range
      s.triangles(f, k) = b >= 250 ? nv + b - 250 : b % nv;
    }
  const sinew::SurfaceReport r = sinew::analyze_surface(s);
  if (r.triangles != nf || r.self_intersections < 0) std::abort();
  sinew::RepairReport rep;
  const sinew::SurfaceMesh fixed = sinew::repair_surface(s, {}, &rep);
  if (fixed.triangles.rows() > 0 &&
      (fixed.triangles.minCoeff() < 0 || fixed.triangles.maxCoeff() >= fixed.vertices.rows()))
    std::abort();
  // repairing twice changes nothing more, apart from orientation fixes a one-sided part cannot settle
  sinew::RepairReport again;
  (void)sinew::repair_surface(fixed, {}, &again);
  if (again.welded_vertices + again.removed_degenerate + again.removed_duplicates + again.removed_unused_vertices > 0)
    std::abort();
  return 0;
}
