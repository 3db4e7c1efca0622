// Surface import through assimp: triangulate, weld, merge every mesh of the
// file into one surface, then convert units and the up axis. By default assimp
// runs in a child process (isolate.hpp): a crash or hang inside it is an error.
// One file, read whole: assimp's scene to one welded surface, in a child process, is one
// sequence; the unit, axis and placement steps are the small functions after it.
#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cstring>
#include <fstream>
#include <string_view>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Geometry>

#include <assimp/Importer.hpp>
#include <assimp/ai_assert.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "mesh/isolate.hpp"
#include "mesh/mesh_io.hpp"

// Debian's assimp is built with its internal checks on, and a failed check aborts the
// process (seen: an OFF face that repeats a vertex, TriangulateProcess.cpp:238). The
// library calls this through the dynamic symbol table, so this definition takes
// precedence: it notes the check and throws, assimp's importer catches it, and the
// import fails with a message instead. The child process around the import still
// guards what remains.
namespace sinew::detail {
thread_local std::string assimp_failed_check;
}
namespace Assimp {
void aiAssertViolation(const char* failed_expression, const char* file, int line) {
  sinew::detail::assimp_failed_check = std::string("assimp's internal check '") + failed_expression + "' failed (" +
                                       file + ":" + std::to_string(line) + ")";
  throw std::runtime_error(sinew::detail::assimp_failed_check);
}
}  // namespace Assimp

namespace sinew {
namespace {

struct RawSurface {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<int, 3>> triangles;  // indices into positions
};

// appends the triangles of one mesh, with the node transform applied
void append_mesh(const aiMesh& mesh, const aiMatrix4x4& transform, RawSurface& out) {
  const int base = static_cast<int>(out.positions.size());
  for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
    const aiVector3D p = transform * mesh.mVertices[i];
    out.positions.push_back({static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)});
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines left over by triangulation
    out.triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                             base + static_cast<int>(face.mIndices[2])});
  }
}

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, RawSurface& out,
                 std::vector<bool>& used) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const unsigned m = node.mMeshes[i];
    if (m >= scene.mNumMeshes) continue;
    used[m] = true;
    append_mesh(*scene.mMeshes[m], transform, out);
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) append_node(scene, *node.mChildren[c], transform, out, used);
}

// the element counts a file's header claims, read without parsing the body, so a
// file that announces millions of faces is refused before assimp allocates for them:
// OFF ("OFF\n<vertices> <faces> <edges>"), PLY ("element vertex N", "element face N")
// and binary STL (the facet count after the 80-byte header). -1: not known.
struct HeaderCounts {
  long long vertices = -1, faces = -1;
};

HeaderCounts header_counts(std::string_view head, long long total_size, const std::string& ext) {
  HeaderCounts c;
  auto number = [](std::string_view& s, long long& out) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n')) s.remove_prefix(1);
    size_t n = 0;
    while (n < s.size() && n < 18 && s[n] >= '0' && s[n] <= '9') ++n;
    if (n == 0) return false;
    out = 0;
    for (size_t i = 0; i < n; ++i) out = out * 10 + (s[i] - '0');
    s.remove_prefix(n);
    return true;
  };
  if (ext == "off") {
    // skip comment lines, then the keyword (OFF, COFF, NOFF, ...), then the counts
    std::string_view s = head;
    while (!s.empty() && (s.front() == '#' || s.front() == '\n' || s.front() == '\r' || s.front() == ' ')) {
      if (s.front() == '#') {
        const size_t eol = s.find('\n');
        s.remove_prefix(eol == std::string_view::npos ? s.size() : eol);
      } else {
        s.remove_prefix(1);
      }
    }
    const size_t key = s.find("OFF");
    if (key == std::string_view::npos || key > 4) return c;
    s.remove_prefix(key + 3);
    long long v = -1, f = -1;
    if (number(s, v) && number(s, f)) {
      c.vertices = v;
      c.faces = f;
    }
  } else if (ext == "ply") {
    const size_t end = head.find("end_header");
    const std::string_view header = head.substr(0, end);
    for (const char* element : {"element vertex", "element face"}) {
      const size_t at = header.find(element);
      if (at == std::string_view::npos) continue;
      std::string_view s = header.substr(at + std::strlen(element));
      long long n = -1;
      if (number(s, n)) (element[8] == 'v' ? c.vertices : c.faces) = n;
    }
  } else if (ext == "stl" && head.size() >= 84) {
    // binary when the size matches the count exactly (what assimp checks too)
    uint32_t n = 0;
    std::memcpy(&n, head.data() + 80, 4);
    if (total_size == 84 + 50ll * n) c.faces = n;
  }
  return c;
}

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

Error too_many_faces(const std::string& path, long long faces, int limit) {
  return Error::invalid("importing '" + path + "': the mesh has " + std::to_string(faces) +
                        " faces, more than the limit of " + std::to_string(limit) +
                        "; decimate it in a mesh tool (MeshLab: Quadric Edge Collapse, Blender: Decimate) to a few "
                        "thousand faces, which is plenty for a soft robot body, or raise max_faces");
}

// the whole import in this process, from a file (memory == nullptr) or from bytes
Result<SurfaceMesh> import_scene(const std::string& path, const void* memory, size_t memory_size,
                                 const std::string& hint, const ImportOptions& options) {
  Assimp::Importer importer;
  // drop everything but positions so that JoinIdenticalVertices welds on position alone
  // (STL facets carry their own normals, OBJ corners their own texture coordinates)
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                          aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                          aiComponent_CAMERAS | aiComponent_MATERIALS);
  // triangulate first and check the coordinates: JoinIdenticalVertices can silently merge a
  // NaN vertex into a finite one, which would hide a broken file
  // the header's counts against the caps, before assimp reads (and allocates for) the body
  if (options.max_faces > 0) {
    std::string head;
    long long total = 0;
    std::string ext = hint;
    if (memory != nullptr) {
      head.assign(static_cast<const char*>(memory), std::min<size_t>(memory_size, 4096));
      total = static_cast<long long>(memory_size);
    } else {
      ext = lower_extension(path);
      std::ifstream in(path, std::ios::binary);
      head.resize(4096);
      in.read(head.data(), static_cast<std::streamsize>(head.size()));
      head.resize(static_cast<size_t>(in.gcount()));
      std::error_code ec;
      total = static_cast<long long>(std::filesystem::file_size(path, ec));
    }
    const HeaderCounts claimed = header_counts(head, total, ext);
    if (claimed.faces > options.max_faces) return too_many_faces(path, claimed.faces, options.max_faces);
    if (claimed.vertices > 4ll * options.max_faces)
      return Error::invalid("importing '" + path + "': the file announces " + std::to_string(claimed.vertices) +
                            " vertices, far more than a mesh within the limit of " +
                            std::to_string(options.max_faces) +
                            " faces has; decimate it in a mesh tool, raise max_faces, or check that the file is intact");
  }

  detail::assimp_failed_check.clear();
  const unsigned steps = aiProcess_Triangulate | aiProcess_RemoveComponent;
  const aiScene* scene = memory != nullptr ? importer.ReadFileFromMemory(memory, memory_size, steps, hint.c_str())
                                           : importer.ReadFile(path, steps);
  auto import_failed = [&]() {
    std::string reason = importer.GetErrorString();
    if (!detail::assimp_failed_check.empty()) reason = detail::assimp_failed_check;
    if (reason.empty()) reason = "unknown reason";
    return Error::invalid("importing '" + path + "' failed: " + reason +
                          " (is it a valid OBJ, STL, PLY or OFF file? try re-exporting it from your CAD tool)");
  };
  if (scene == nullptr) return import_failed();
  // the face cap, before welding and copying
  long long faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) faces += scene->mMeshes[m]->mNumFaces;
  if (options.max_faces > 0 && faces > options.max_faces) return too_many_faces(path, faces, options.max_faces);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& p = mesh.mVertices[i];
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
        return Error::invalid("importing '" + path + "': vertex " + std::to_string(i) + " of mesh " +
                              std::to_string(m) + " has a NaN or infinite coordinate (" + std::to_string(p.x) +
                              ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
                              "); repair or re-export the file");
      }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) return import_failed();

  RawSurface raw;
  std::vector<bool> used(scene->mNumMeshes, false);
  if (scene->mRootNode != nullptr) append_node(*scene, *scene->mRootNode, aiMatrix4x4(), raw, used);
  // meshes that no node refers to are still part of the file: take them untransformed
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    if (!used[m]) append_mesh(*scene->mMeshes[m], aiMatrix4x4(), raw);
  }
  if (raw.triangles.empty()) {
    return Error::invalid("importing '" + path + "': the file contains no triangles (" +
                          std::to_string(scene->mNumMeshes) +
                          " meshes; only points or lines?); export the part as a closed surface mesh");
  }

  // weld exact duplicate positions and keep only referenced vertices, in first-use order
  std::map<std::array<double, 3>, int> index_of;
  std::vector<int> remap(raw.positions.size(), -1);
  std::vector<std::array<double, 3>> welded;
  for (const auto& t : raw.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int v = t[k];
      if (v < 0 || static_cast<size_t>(v) >= raw.positions.size()) {
        return Error::invalid("importing '" + path + "': a face refers to vertex " + std::to_string(v) +
                              " of " + std::to_string(raw.positions.size()) + "; the file is corrupt, re-export it");
      }
      if (remap[v] >= 0) continue;
      const auto& p = raw.positions[v];
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
        return Error::invalid("importing '" + path + "': vertex " + std::to_string(v) +
                              " has a NaN or infinite coordinate; repair or re-export the file");
      }
      auto [it, inserted] = index_of.emplace(p, static_cast<int>(welded.size()));
      if (inserted) welded.push_back(p);
      remap[v] = it->second;
    }
  }

  SurfaceMesh surface;
  surface.vertices.resize(static_cast<Eigen::Index>(welded.size()), 3);
  const double s = options.unit_scale;
  const Result<Eigen::Matrix3d> rotation = file_rotation(options.up_axis, options.forward_axis);
  if (!rotation) return Error::invalid("importing '" + path + "': " + rotation.error().message);
  for (size_t i = 0; i < welded.size(); ++i) {
    const Eigen::Vector3d q = *rotation * Eigen::Vector3d(welded[i][0] * s, welded[i][1] * s, welded[i][2] * s);
    if (!q.allFinite()) {
      return Error::invalid("importing '" + path + "': vertex " + std::to_string(i) +
                            " overflows after scaling by " + std::to_string(s) + "; check the unit scale");
    }
    // a body beyond a thousand kilometres is a unit mistake, and its volumes would overflow
    if (q.cwiseAbs().maxCoeff() > 1e6) {
      return Error::invalid("importing '" + path + "': vertex " + std::to_string(i) + " lies at " +
                            std::to_string(q.cwiseAbs().maxCoeff()) +
                            " m, beyond the limit of 1e6 m; check the unit scale (0.001 for files in mm)");
    }
    surface.vertices.row(static_cast<Eigen::Index>(i)) = q.transpose();
  }
  surface.triangles.resize(static_cast<Eigen::Index>(raw.triangles.size()), 3);
  for (size_t f = 0; f < raw.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) surface.triangles(static_cast<Eigen::Index>(f), k) = remap[raw.triangles[f][k]];
  }
  // fit to a length (over the unit scale), then onto the ground
  double fit = 1.0;
  if (options.fit_length > 0) {
    fit = fit_scale(surface, options.fit_length);
    if (!(fit > 0) || !std::isfinite(fit))
      return Error::invalid("importing '" + path + "': the surface has no horizontal extent to fit to " +
                            std::to_string(options.fit_length) + " m; give a unit scale instead");
  }
  if (fit != 1.0 || options.on_ground) surface = placed(surface, place_surface(surface, fit, options.on_ground));
  return surface;
}

constexpr uint8_t kReplySurface = 1, kReplyError = 2;

std::string encode_surface(const Result<SurfaceMesh>& r) {
  ReplyWriter w;
  if (!r) {
    w.u8(kReplyError);
    w.i64(static_cast<int64_t>(r.error().code));
    w.str(r.error().message);
    return w.bytes();
  }
  w.u8(kReplySurface);
  w.i64(r->vertices.rows());
  w.i64(r->triangles.rows());
  w.raw(r->vertices.data(), static_cast<size_t>(r->vertices.size()) * sizeof(double));
  w.raw(r->triangles.data(), static_cast<size_t>(r->triangles.size()) * sizeof(int));
  return w.bytes();
}

// the child's reply, every size checked against the bytes that arrived
Result<SurfaceMesh> decode_surface(const std::string& payload, const std::string& path) {
  const Error bad = Error::invalid("importing '" + path + "': the import process sent an unreadable reply; retry");
  ReplyReader r(payload);
  uint8_t kind = 0;
  if (!r.u8(kind)) return bad;
  if (kind == kReplyError) {
    int64_t code = 0;
    std::string message;
    if (!r.i64(code) || code < 0 || code > static_cast<int64_t>(ErrorCode::kInternal) || !r.str(message, 1 << 20) ||
        !r.at_end())
      return bad;
    return Error{static_cast<ErrorCode>(code), message};
  }
  int64_t nv = 0, nf = 0;
  if (kind != kReplySurface || !r.i64(nv) || !r.i64(nf) || nv < 0 || nf < 0 || nv > INT_MAX || nf > INT_MAX) return bad;
  if (static_cast<uint64_t>(nv) * 3 * sizeof(double) + static_cast<uint64_t>(nf) * 3 * sizeof(int) != r.remaining())
    return bad;
  SurfaceMesh s;
  s.vertices.resize(nv, 3);
  s.triangles.resize(nf, 3);
  if (!r.raw(s.vertices.data(), static_cast<size_t>(nv) * 3 * sizeof(double)) ||
      !r.raw(s.triangles.data(), static_cast<size_t>(nf) * 3 * sizeof(int)))
    return bad;
  if (!s.vertices.allFinite() || (nf > 0 && (s.triangles.minCoeff() < 0 || s.triangles.maxCoeff() >= nv))) return bad;
  return s;
}

// runs the import in a child process when options.isolate (a crash or hang there is an error)
template <class Import>
Result<SurfaceMesh> guarded(const std::string& name, const ImportOptions& options, Import import) {
  if (!options.isolate) return import();
  IsolateOptions iso;
  iso.time_limit_s = options.time_limit_s;
  iso.cancel = options.cancel;
  iso.what = "the assimp importer";
  iso.failure_code = ErrorCode::kInvalidInput;
  Result<std::string> payload = run_isolated([&](int fd) { write_reply(fd, encode_surface(import())); }, iso);
  if (!payload) return Error{payload.error().code, "importing '" + name + "': " + payload.error().message};
  return decode_surface(*payload, name);
}

}  // namespace

Result<SurfaceMesh> import_surface(const std::string& path, const ImportOptions& options) {
  if (!(std::isfinite(options.unit_scale) && options.unit_scale > 0.0)) {
    return Error::invalid("importing '" + path + "': unit scale " + std::to_string(options.unit_scale) +
                          " is not a positive number (use 1 for metres, 0.001 for millimetres)");
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return Error::io("importing '" + path + "': the file does not exist (check the path and the working folder)");
  }
  if (std::filesystem::is_directory(path, ec)) {
    return Error::io("importing '" + path + "': this is a folder, not a mesh file (choose an OBJ, STL, PLY or OFF file)");
  }
  // the size cap, before anything reads the file
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && options.max_file_bytes > 0 && static_cast<long long>(bytes) > options.max_file_bytes) {
    return Error::invalid("importing '" + path + "': the file is " + std::to_string(bytes >> 20) +
                          " MB, more than the limit of " + std::to_string(options.max_file_bytes >> 20) +
                          " MB; decimate the mesh in a mesh tool (MeshLab, Blender: Decimate) or raise max_file_bytes");
  }

  return guarded(path, options, [&] { return import_scene(path, nullptr, 0, "", options); });
}

Result<SurfaceMesh> import_surface_from_memory(const void* data, size_t size, const std::string& format_hint,
                                               const ImportOptions& options) {
  const std::string name = "<memory>." + format_hint;
  if (!(std::isfinite(options.unit_scale) && options.unit_scale > 0.0)) {
    return Error::invalid("importing '" + name + "': unit scale is not a positive number");
  }
  if (size == 0) return Error::invalid("importing '" + name + "': the data is empty");
  if (options.max_file_bytes > 0 && static_cast<long long>(size) > options.max_file_bytes)
    return Error::invalid("importing '" + name + "': " + std::to_string(size) + " bytes is over the size limit");
  // the child is a fork: it reads the caller's bytes where they are
  return guarded(name, options, [&] { return import_scene(name, data, size, format_hint, options); });
}

// ---------------------------------------------------------------- scale and placement

Eigen::Vector3d axis_vector(UpAxis a) {
  switch (a) {
    case UpAxis::kX: return Eigen::Vector3d::UnitX();
    case UpAxis::kY: return Eigen::Vector3d::UnitY();
    case UpAxis::kZ: return Eigen::Vector3d::UnitZ();
    case UpAxis::kNegX: return -Eigen::Vector3d::UnitX();
    case UpAxis::kNegY: return -Eigen::Vector3d::UnitY();
    case UpAxis::kNegZ: return -Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::UnitY();
}

Result<Eigen::Matrix3d> file_rotation(UpAxis up, std::optional<UpAxis> forward) {
  const Eigen::Vector3d u = axis_vector(up);
  // the imports before a forward axis could be chosen kept the file's x forward (its -y for x up)
  const Eigen::Vector3d f = forward ? axis_vector(*forward)
                            : up == UpAxis::kX      ? Eigen::Vector3d(-Eigen::Vector3d::UnitY())
                            : up == UpAxis::kNegX   ? Eigen::Vector3d(Eigen::Vector3d::UnitY())
                                                    : Eigen::Vector3d(Eigen::Vector3d::UnitX());
  if (std::abs(f.dot(u)) > 0.5)
    return Error::invalid(std::string("the forward axis must be square to the up axis (up is ") +
                          enum_word(up) + ", forward " + enum_word(*forward) + "): choose one of the other two axes");
  Eigen::Matrix3d R;
  R.row(0) = f.transpose();            // forward becomes +x
  R.row(1) = u.transpose();            // up becomes +y
  R.row(2) = f.cross(u).transpose();   // and +z completes the right-handed frame
  return R;
}

double horizontal_extent(const SurfaceMesh& surface) {
  if (surface.vertices.rows() == 0) return 0.0;
  const Eigen::RowVector3d size = surface.vertices.colwise().maxCoeff() - surface.vertices.colwise().minCoeff();
  return std::max(size.x(), size.z());
}

double fit_scale(const SurfaceMesh& surface, double length) {
  const double extent = horizontal_extent(surface);
  return extent > 0 && length > 0 ? length / extent : 0.0;
}

SurfacePlacement place_surface(const SurfaceMesh& surface, double scale, bool on_ground) {
  SurfacePlacement p;
  p.scale = scale;
  if (on_ground && surface.vertices.rows() > 0) {
    const Eigen::Vector3d lo = scale * surface.vertices.colwise().minCoeff().transpose(),
                          hi = scale * surface.vertices.colwise().maxCoeff().transpose();
    p.offset = Eigen::Vector3d(-0.5 * (lo.x() + hi.x()), -lo.y(), -0.5 * (lo.z() + hi.z()));
  }
  return p;
}

SurfaceMesh placed(const SurfaceMesh& surface, const SurfacePlacement& placement) {
  SurfaceMesh out = surface;
  for (Eigen::Index i = 0; i < out.vertices.rows(); ++i)
    out.vertices.row(i) = placement.apply(surface.vertices.row(i).transpose()).transpose();
  return out;
}

}  // namespace sinew
