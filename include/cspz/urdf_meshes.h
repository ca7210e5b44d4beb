// The mesh files of a URDF chain's collision shapes (STL, DAE and the other formats Assimp
// reads), loaded into UrdfRobotSpec::meshes so that the model, and every file written from it,
// carries them: a reader never opens a path a file names.
#pragma once

#include <map>
#include <string>

#include "cspz/robot.h"
#include "cspz/status.h"

namespace cspz {

struct UrdfMeshOptions {
  std::string package_path;  // "package://NAME/REST" is read from package_path/NAME/REST
  std::string base_dir;      // other relative paths are read from here (the URDF file's folder)
};

// The meshes of the collision elements of the links on the chain of `spec` (its urdf_text,
// base_link and tip_link), by their filename attribute as written; "file://" is stripped.
// Errors: the URDF's own; a package:// path without options.package_path (invalid argument); a
// file that cannot be read or holds no triangle (not found, invalid argument), named by its path.
Result<std::map<std::string, TriangleMesh>> load_urdf_meshes(const UrdfRobotSpec& spec, const UrdfMeshOptions& options);

}  // namespace cspz
