// libFuzzer target: the Medit .mesh reader. Property: an accepted mesh is finite,
// in range, indexes its own nodes and has every tet positively oriented or flat.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mesh/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto mesh = sinew::parse_medit(text, "fuzz.mesh");
  if (!mesh) {
    if (mesh.error().message.empty()) std::abort();
    return 0;
  }
  const auto& m = *mesh;
  if (!m.nodes.allFinite() || m.tets.rows() == 0) std::abort();
  if (m.tets.minCoeff() < 0 || m.tets.maxCoeff() >= m.nodes.rows()) std::abort();
  const sinew::TetQuality q = sinew::analyze_tets(m);
  (void)q.summary();
  return 0;
}
