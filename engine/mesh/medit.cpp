// Medit ASCII .mesh files: Vertices and Tetrahedra; other sections are skipped.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "common/atomic_file.hpp"
#include "mesh/mesh_io.hpp"

namespace sinew {
namespace {

constexpr double kMaxCoordinate = 1e6;  // [m]: larger positions are a unit mistake, and overflow volumes

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
    } else {
      const size_t start = i;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i])) && s[i] != '#') ++i;
      tokens.push_back({s.substr(start, i - start), line});
    }
  }
  return tokens;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// a section keyword starts with a letter (nan and inf are numbers, if broken ones)
bool is_keyword(std::string_view t) {
  if (t.empty() || !std::isalpha(static_cast<unsigned char>(t[0]))) return false;
  return !(iequals(t, "nan") || iequals(t, "inf") || iequals(t, "infinity") || iequals(t, "-nan"));
}

class Parser {
 public:
  Parser(const std::string& path, std::vector<Token> tokens) : path_(path), tokens_(std::move(tokens)) {}

  bool done() const { return pos_ >= tokens_.size(); }
  size_t remaining() const { return tokens_.size() - pos_; }
  const Token& peek() const { return tokens_[pos_]; }
  const Token& next() { return tokens_[pos_++]; }

  Error error_at(int line, const std::string& what) const {
    return Error::invalid("reading '" + path_ + "', line " + std::to_string(line) + ": " + what);
  }
  Error error_here(const std::string& what) const {
    const int line = done() ? (tokens_.empty() ? 1 : tokens_.back().line) : peek().line;
    return error_at(line, what + (done() ? " (the file ends early: is it truncated?)" : ""));
  }

  // an integer; false with `err` set when the next token is not one
  bool integer(const char* what, long long& value, Error& err) {
    if (done()) {
      err = error_here(std::string("expected ") + what);
      return false;
    }
    const Token& t = next();
    auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), value);
    if (ec != std::errc() || ptr != t.text.data() + t.text.size()) {
      err = error_at(t.line, std::string("expected ") + what + ", found '" + std::string(t.text) + "'");
      return false;
    }
    return true;
  }

  bool real(const char* what, double& value, Error& err) {
    if (done()) {
      err = error_here(std::string("expected ") + what);
      return false;
    }
    const Token& t = next();
    std::string_view text = t.text;
    if (!text.empty() && text[0] == '+') text.remove_prefix(1);
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || ptr != text.data() + text.size()) {
      err = error_at(t.line, std::string("expected ") + what + ", found '" + std::string(t.text) + "'");
      return false;
    }
    if (!std::isfinite(value)) {
      err = error_at(t.line, std::string(what) + " is '" + std::string(t.text) +
                                 "', not a finite number; repair the file or export it again");
      return false;
    }
    if (std::abs(value) > kMaxCoordinate) {
      err = error_at(t.line, std::string(what) + " is " + std::string(t.text) +
                                 " m, beyond the limit of 1e6 m; is the file in the wrong unit? rescale it");
      return false;
    }
    return true;
  }

 private:
  std::string path_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
};

void append_number(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  out.append(buf, ptr);
}

}  // namespace

Result<TetMesh> read_medit(const std::string& path) {
  auto content = read_file(path);
  if (!content.ok()) {
    return Error::io("reading Medit mesh: " + content.error().message + " (check the path)");
  }
  return parse_medit(*content, path);
}

Result<TetMesh> parse_medit(const std::string& text, const std::string& path) {
  Parser p(path, tokenize(text));
  Error err;
  bool have_version = false, have_vertices = false, have_tets = false;
  std::vector<double> coords;
  std::vector<int> tets;
  std::vector<int> tet_lines;
  int vertex_count = 0;

  while (!p.done()) {
    const Token key = p.next();
    if (!is_keyword(key.text)) {
      return p.error_at(key.line, "expected a section keyword such as Vertices or Tetrahedra, found '" +
                                      std::string(key.text) + "'");
    }
    if (iequals(key.text, "End")) break;
    if (iequals(key.text, "MeshVersionFormatted")) {
      long long version = 0;
      if (!p.integer("a version number after MeshVersionFormatted", version, err)) return err;
      if (version < 1 || version > 2)
        return p.error_at(key.line, "unsupported MeshVersionFormatted " + std::to_string(version) + " (1 or 2 expected)");
      have_version = true;
    } else if (iequals(key.text, "Dimension")) {
      long long dim = 0;
      if (!p.integer("the dimension after Dimension", dim, err)) return err;
      if (dim != 3)
        return p.error_at(key.line, "Dimension " + std::to_string(dim) + " is not supported; only 3D meshes are");
    } else if (iequals(key.text, "Vertices")) {
      if (have_vertices) return p.error_at(key.line, "a second Vertices section");
      long long n = 0;
      if (!p.integer("the number of vertices", n, err)) return err;
      if (n < 0 || n > 100000000) return p.error_at(key.line, "invalid vertex count " + std::to_string(n));
      vertex_count = static_cast<int>(n);
      // memory for what the file can hold (four numbers a vertex), not for what its header claims
      coords.reserve(std::min(static_cast<size_t>(n), p.remaining() / 4) * 3);
      for (long long i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) {
          double x = 0;
          if (!p.real("a vertex coordinate", x, err)) return err;
          coords.push_back(x);
        }
        long long ref = 0;
        if (!p.integer("a vertex reference number", ref, err)) return err;
      }
      have_vertices = true;
    } else if (iequals(key.text, "Tetrahedra")) {
      if (have_tets) return p.error_at(key.line, "a second Tetrahedra section");
      long long n = 0;
      if (!p.integer("the number of tetrahedra", n, err)) return err;
      if (n < 0 || n > 1000000000) return p.error_at(key.line, "invalid tetrahedron count " + std::to_string(n));
      // memory for what the file can hold (five numbers a tet)
      const size_t fits = std::min(static_cast<size_t>(n), p.remaining() / 5);
      tets.reserve(fits * 4);
      tet_lines.reserve(fits);
      for (long long i = 0; i < n; ++i) {
        tet_lines.push_back(p.done() ? 0 : p.peek().line);
        tets.resize(tets.size() + 4);
        for (int k = 0; k < 4; ++k) {
          long long v = 0;
          if (!p.integer("a tetrahedron node index", v, err)) return err;
          if (v < 1 || v > 2000000000)
            return p.error_at(tet_lines[static_cast<size_t>(i)],
                              "tetrahedron " + std::to_string(i + 1) + " has node index " + std::to_string(v) +
                                  "; indices start at 1");
          tets[static_cast<size_t>(4 * i + k)] = static_cast<int>(v - 1);
        }
        long long ref = 0;
        if (!p.integer("a tetrahedron reference number", ref, err)) return err;
      }
      have_tets = true;
    } else {
      // unknown section (Triangles, Edges, Corners, ...): skip its numbers
      while (!p.done() && !is_keyword(p.peek().text)) p.next();
    }
  }
  if (!have_version) {
    return Error::invalid("reading '" + path + "': no MeshVersionFormatted header; this is not a Medit .mesh file");
  }
  if (!have_vertices) return Error::invalid("reading '" + path + "': the file has no Vertices section");
  if (!have_tets || tets.empty()) {
    return Error::invalid("reading '" + path +
                          "': the file has no tetrahedra (a surface-only mesh?); import the surface and "
                          "tetrahedralize it instead");
  }
  for (size_t i = 0; i < tet_lines.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const int v = tets[4 * i + static_cast<size_t>(k)];
      if (v >= vertex_count) {
        return p.error_at(tet_lines[i], "tetrahedron " + std::to_string(i + 1) + " refers to vertex " +
                                            std::to_string(v + 1) + " but the file has only " +
                                            std::to_string(vertex_count) + " vertices");
      }
    }
  }

  TetMesh mesh;
  mesh.nodes.resize(vertex_count, 3);
  for (int i = 0; i < vertex_count; ++i)
    for (int k = 0; k < 3; ++k) mesh.nodes(i, k) = coords[static_cast<size_t>(3 * i + k)];
  const auto m = static_cast<Eigen::Index>(tet_lines.size());
  mesh.tets.resize(m, 4);
  for (Eigen::Index t = 0; t < m; ++t) {
    for (int k = 0; k < 4; ++k) mesh.tets(t, k) = tets[static_cast<size_t>(4 * t + k)];
    // other tools may use the opposite orientation convention: make every tet positive
    const Eigen::Vector3d p0 = mesh.nodes.row(mesh.tets(t, 0)).transpose();
    const double det = (mesh.nodes.row(mesh.tets(t, 1)).transpose() - p0)
                           .dot((mesh.nodes.row(mesh.tets(t, 2)).transpose() - p0)
                                    .cross(mesh.nodes.row(mesh.tets(t, 3)).transpose() - p0));
    if (det < 0) std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
  }
  return mesh;
}

Status write_medit(const std::string& path, const TetMesh& mesh) {
  const auto n = mesh.nodes.rows();
  if (!mesh.nodes.allFinite()) {
    return Error::invalid("writing '" + path + "': the mesh has NaN or infinite node coordinates");
  }
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    for (int k = 0; k < 4; ++k) {
      if (mesh.tets(t, k) < 0 || mesh.tets(t, k) >= n) {
        return Error::invalid("writing '" + path + "': tet " + std::to_string(t) + " refers to node " +
                              std::to_string(mesh.tets(t, k)) + " but the mesh has " + std::to_string(n) + " nodes");
      }
    }
  }
  std::string out;
  out.reserve(static_cast<size_t>(n) * 64 + static_cast<size_t>(mesh.tets.rows()) * 40 + 128);
  out += "MeshVersionFormatted 1\n\nDimension 3\n\nVertices\n" + std::to_string(n) + "\n";
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      append_number(out, mesh.nodes(i, k));
      out += ' ';
    }
    out += "0\n";
  }
  out += "\nTetrahedra\n" + std::to_string(mesh.tets.rows()) + "\n";
  for (Eigen::Index t = 0; t < mesh.tets.rows(); ++t) {
    for (int k = 0; k < 4; ++k) {
      out += std::to_string(mesh.tets(t, k) + 1);
      out += ' ';
    }
    out += "0\n";
  }
  out += "\nEnd\n";
  return write_file_atomic(path, out);
}

}  // namespace sinew
