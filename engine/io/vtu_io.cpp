#include "io/vtu_io.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>

#include "common/atomic_file.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew {

std::string vtu_frame_name(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%04d.vtu", frame);
  return buf;
}

Status write_vtu_animation(const std::string& dir, const TetMesh& rest, const std::vector<Eigen::VectorXd>& states,
                           double dt) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Error::io("VTU folder '" + dir + "' does not exist; create it or choose another folder");
  const Eigen::Index n = rest.nodes.rows();
  std::string pvd =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  TetMesh frame;
  frame.tets = rest.tets;
  for (size_t k = 0; k < states.size(); ++k) {
    const Eigen::VectorXd& x = states[k];
    if (x.size() != 3 * n)
      return Error::invalid(std::string("VTU frame ") + std::to_string(k) + ": the state has " + std::to_string(x.size()) +
                            " values but the mesh has " + std::to_string(n) + " nodes (3 values each)");
    frame.nodes = Eigen::Map<const RowMatrixX3d>(x.data(), n, 3);
    VtuField displacement{"displacement", frame.nodes - rest.nodes};
    const std::string name = vtu_frame_name(static_cast<int>(k));
    if (Status s = write_vtu((fs::path(dir) / name).string(), frame, {displacement}); !s) return s.error();
    // the shortest text that reads back to k dt, so ParaView's time matches the trajectory file's
    char t[32];
    auto [end, err] = std::to_chars(t, t + sizeof t, static_cast<double>(k) * dt);
    pvd += "    <DataSet timestep=\"";
    pvd.append(t, end);
    pvd += "\" group=\"\" part=\"0\" file=\"" + name + "\"/>\n";
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  return write_file_atomic((fs::path(dir) / "motion.pvd").string(), pvd);
}

}  // namespace sinew
