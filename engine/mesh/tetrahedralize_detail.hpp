#pragma once
// Test seam of the TetGen guard: the same parent side (validation, child process,
// reply decoding, output checks) with the child's body replaced, so tests can make
// the child crash, abort, exit, hang or send garbage.
#include "mesh/isolate.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew::detail {

// options.isolate must be true; child_body runs in the child instead of TetGen
Result<TetMesh> tetrahedralize_with_child(const SurfaceMesh& surface, const TetrahedralizeOptions& options,
                                          const ChildBody& child_body);

// the reply TetGen's child sends: a mesh, or a TetGen error code (-1: another failure) and message
std::string encode_tet_reply(const TetMesh& mesh);
std::string encode_tet_error(int tetgen_code, const std::string& message);

}  // namespace sinew::detail
