#include "cspz/urdf_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cspz/urdf_meshes.h"

namespace cspz {
namespace {

Result<std::string> read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::not_found("cannot read " + what + " " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Result<std::optional<SrdfPairs>> read_urdf_files(const UrdfFiles& files, UrdfRobotSpec* spec) {
  CSPZ_ASSIGN_OR_RETURN(spec->urdf_text, read_text_file(files.urdf, "URDF file"));
  const UrdfMeshOptions mesh_options{files.package_path, std::filesystem::path(files.urdf).parent_path().string()};
  Result<std::map<std::string, TriangleMesh>> meshes = load_urdf_meshes(*spec, mesh_options);
  if (!meshes.is_ok()) return meshes.status().with_context(files.urdf);
  spec->meshes = std::move(*meshes);
  if (files.srdf.empty()) return std::optional<SrdfPairs>();
  CSPZ_ASSIGN_OR_RETURN(const std::string srdf_text, read_text_file(files.srdf, "SRDF file"));
  Result<SrdfPairs> pairs = read_srdf_pairs(*spec, srdf_text);
  if (!pairs.is_ok()) return pairs.status().with_context("UrdfFiles::srdf " + files.srdf);
  for (const SrdfDisabledPair& p : pairs->kept) spec->allowed_pairs.emplace_back(p.link1, p.link2);
  return std::optional<SrdfPairs>(std::move(*pairs));
}

}  // namespace cspz
