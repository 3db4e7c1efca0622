// Surface import through assimp: triangulate, weld, merge every mesh of the
// file into one surface, then convert units and the up axis.
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "mesh/mesh_io.hpp"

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
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_RemoveComponent);
  auto import_failed = [&]() {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unknown reason";
    return Error::invalid("importing '" + path + "' failed: " + reason +
                          " (is it a valid OBJ, STL, PLY or OFF file? try re-exporting it from your CAD tool)");
  };
  if (scene == nullptr) return import_failed();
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
  for (size_t i = 0; i < welded.size(); ++i) {
    const double x = welded[i][0] * s, y = welded[i][1] * s, z = welded[i][2] * s;
    Eigen::Vector3d q(x, y, z);  // UpAxis::kY: the file's axes are the engine's
    if (options.up_axis == UpAxis::kZ) q = {x, z, -y};  // rotation about x: file +z becomes +y
    if (options.up_axis == UpAxis::kX) q = {-y, x, z};  // rotation about z: file +x becomes +y
    if (!q.allFinite()) {
      return Error::invalid("importing '" + path + "': vertex " + std::to_string(i) +
                            " overflows after scaling by " + std::to_string(s) + "; check the unit scale");
    }
    surface.vertices.row(static_cast<Eigen::Index>(i)) = q.transpose();
  }
  surface.triangles.resize(static_cast<Eigen::Index>(raw.triangles.size()), 3);
  for (size_t f = 0; f < raw.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) surface.triangles(static_cast<Eigen::Index>(f), k) = remap[raw.triangles[f][k]];
  }
  return surface;
}

}  // namespace sinew
