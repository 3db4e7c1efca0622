// VTK XML UnstructuredGrid (ASCII) of linear tets, for ParaView.
#include <charconv>
#include <string>

#include "common/atomic_file.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew {
namespace {

void append_number(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&apos;"; break;
      default: r += c;
    }
  }
  return r;
}

void append_rows(std::string& out, const RowMatrixX3d& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += "          ";
    for (int k = 0; k < 3; ++k) {
      append_number(out, m(i, k));
      out += k < 2 ? ' ' : '\n';
    }
  }
}

}  // namespace

Status write_vtu(const std::string& path, const TetMesh& mesh, const std::vector<VtuField>& point_fields) {
  const auto n = mesh.nodes.rows();
  const auto m = mesh.tets.rows();
  for (Eigen::Index t = 0; t < m; ++t) {
    for (int k = 0; k < 4; ++k) {
      if (mesh.tets(t, k) < 0 || mesh.tets(t, k) >= n) {
        return Error::invalid("writing '" + path + "': tet " + std::to_string(t) + " refers to node " +
                              std::to_string(mesh.tets(t, k)) + " but the mesh has " + std::to_string(n) + " nodes");
      }
    }
  }
  for (const auto& f : point_fields) {
    if (f.name.empty()) return Error::invalid("writing '" + path + "': a point field has no name; give every field a name");
    if (f.values.rows() != n) {
      return Error::invalid("writing '" + path + "': point field '" + f.name + "' has " +
                            std::to_string(f.values.rows()) + " rows but the mesh has " + std::to_string(n) +
                            " nodes; pass one 3-vector per node");
    }
  }

  std::string out;
  out.reserve(static_cast<size_t>(n) * 64 * (1 + point_fields.size()) + static_cast<size_t>(m) * 48 + 1024);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(m) + "\">\n";
  if (!point_fields.empty()) {
    out += "      <PointData Vectors=\"" + xml_escape(point_fields.front().name) + "\">\n";
    for (const auto& f : point_fields) {
      out += "        <DataArray type=\"Float64\" Name=\"" + xml_escape(f.name) +
             "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      append_rows(out, f.values);
      out += "        </DataArray>\n";
    }
    out += "      </PointData>\n";
  }
  out += "      <Points>\n";
  out += "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  append_rows(out, mesh.nodes);
  out += "        </DataArray>\n";
  out += "      </Points>\n";
  out += "      <Cells>\n";
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < m; ++t) {
    out += "          ";
    for (int k = 0; k < 4; ++k) {
      out += std::to_string(mesh.tets(t, k));
      out += k < 3 ? ' ' : '\n';
    }
  }
  out += "        </DataArray>\n";
  out += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < m; ++t) {
    out += "          " + std::to_string(4 * (t + 1)) + "\n";
  }
  out += "        </DataArray>\n";
  out += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (Eigen::Index t = 0; t < m; ++t) out += "          10\n";  // VTK_TETRA
  out += "        </DataArray>\n";
  out += "      </Cells>\n";
  out += "    </Piece>\n";
  out += "  </UnstructuredGrid>\n";
  out += "</VTKFile>\n";
  return write_file_atomic(path, out);
}

}  // namespace sinew
