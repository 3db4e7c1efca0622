// libFuzzer target: the surface importers (assimp, guarded in a child process, through import_surface_from_memory)
// for OBJ, STL (ascii and binary), PLY and OFF, then our analysis and repairs of
// whatever comes out. The first byte picks the format. Property: an imported surface
// is finite, in range and indexes its own vertices; repair keeps that true.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mesh/mesh_io.hpp"

namespace {

void check(const sinew::SurfaceMesh& s) {
  if (!s.vertices.allFinite()) std::abort();
  if (s.vertices.rows() > 0 && s.vertices.cwiseAbs().maxCoeff() > 1e6) std::abort();
  if (s.triangles.rows() > 0 && (s.triangles.minCoeff() < 0 || s.triangles.maxCoeff() >= s.vertices.rows()))
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kFormats[] = {"obj", "stl", "ply", "off"};
  const std::string format = kFormats[data[0] % 4];
  sinew::ImportOptions options;
  options.max_faces = 20000;
  // In this process, unguarded: a memory error in the import is then the sanitizers' to
  // see (in the guard's child it would only be a crashed child, a typed error). assimp's
  // own crashes (two found so far) stop the run; fuzz/run.sh fuzzes in fork mode, keeps
  // going past them and sorts them from ours. FUZZ_ISOLATE=1 fuzzes through the guard
  // instead, as the editor and the CLI import (about 20x slower: a fork per input).
  static const bool isolate = std::getenv("FUZZ_ISOLATE") != nullptr;
  options.isolate = isolate;
  options.time_limit_s = 5;
  auto surface = sinew::import_surface_from_memory(data + 1, size - 1, format, options);
  if (!surface) {
    if (surface.error().message.empty()) std::abort();
    return 0;
  }
  check(*surface);
  const sinew::SurfaceReport report = sinew::analyze_surface(*surface, {.max_pair_tests = 20000});
  (void)report.summary();
  sinew::RepairReport repair;
  const sinew::SurfaceMesh fixed = sinew::repair_surface(*surface, {}, &repair);
  check(fixed);
  if (fixed.triangles.rows() > surface->triangles.rows()) std::abort();
  return 0;
}
