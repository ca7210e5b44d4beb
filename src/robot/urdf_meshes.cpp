#include "cspz/urdf_meshes.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <string_view>

#include "robot/urdf_chain.h"

namespace cspz {
namespace {

Result<std::string> mesh_path(const std::string& filename, const UrdfMeshOptions& options) {
  constexpr std::string_view kPackage = "package://", kFile = "file://";
  const std::string_view name(filename);
  if (name.starts_with(kPackage)) {
    if (options.package_path.empty()) {
      return Status::invalid_argument("mesh '" + filename + "' needs UrdfMeshOptions::package_path");
    }
    return (std::filesystem::path(options.package_path) / name.substr(kPackage.size())).string();
  }
  const std::filesystem::path path(name.starts_with(kFile) ? name.substr(kFile.size()) : name);
  return (path.is_absolute() || options.base_dir.empty() ? path : std::filesystem::path(options.base_dir) / path)
      .string();
}

Result<TriangleMesh> read_mesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) return Status::not_found("cannot read mesh file " + path);
  Assimp::Importer importer;
  // Node transforms applied to the vertices, shared vertices merged, polygons cut into triangles.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr) {
    return Status::invalid_argument("cannot read mesh file " + path + ": " + importer.GetErrorString());
  }
  TriangleMesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    const auto first = static_cast<uint32_t>(out.vertices.size() / 3);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      out.vertices.insert(out.vertices.end(), {mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      for (unsigned k = 0; k < 3; ++k) out.triangles.push_back(first + face.mIndices[k]);
    }
  }
  if (out.triangles.empty()) return Status::invalid_argument("mesh file " + path + " holds no triangle");
  return out;
}

}  // namespace

Result<std::map<std::string, TriangleMesh>> load_urdf_meshes(const UrdfRobotSpec& spec,
                                                             const UrdfMeshOptions& options) {
  CSPZ_ASSIGN_OR_RETURN(const auto model, detail::parse_urdf(spec.urdf_text));
  CSPZ_ASSIGN_OR_RETURN(const auto path, detail::chain_path(*model, spec.base_link, spec.tip_link));
  std::map<std::string, TriangleMesh> meshes;
  for (const auto& link : path) {
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::MESH) continue;
      const std::string& filename = static_cast<const urdf::Mesh&>(*c->geometry).filename;
      if (meshes.count(filename)) continue;
      Result<std::string> file = mesh_path(filename, options);
      if (!file.is_ok()) return file.status().with_context("link '" + link->name + "'");
      CSPZ_ASSIGN_OR_RETURN(meshes[filename], read_mesh(*file));
    }
  }
  return meshes;
}

}  // namespace cspz
