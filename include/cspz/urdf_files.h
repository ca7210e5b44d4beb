// A URDF robot's description read from its files: the URDF, the mesh files its chain's collision
// shapes name, and optionally an SRDF whose disabled pairs are never checked. What `cspz sample
// --urdf`, `compress --urdf`, `robot --urdf` and Python's cspz.sample_urdf read.
#pragma once

#include <optional>
#include <string>

#include "cspz/robot.h"
#include "cspz/srdf.h"
#include "cspz/status.h"

namespace cspz {

struct UrdfFiles {
  std::string urdf;          // the URDF file
  std::string package_path;  // "package://NAME/REST" meshes are read from package_path/NAME/REST;
                             // other relative mesh paths beside the URDF
  std::string srdf;          // an SRDF file, or empty for none
};

// Sets spec->urdf_text and spec->meshes from the files (spec's base_link and tip_link name the
// chain) and appends the SRDF's disabled pairs on the chain to spec->allowed_pairs. Returns what
// the SRDF gave, or nullopt without one. Errors: a URDF or SRDF file that cannot be read (not
// found), load_urdf_meshes' errors in the URDF file's context, read_srdf_pairs' in
// "UrdfFiles::srdf <file>".
Result<std::optional<SrdfPairs>> read_urdf_files(const UrdfFiles& files, UrdfRobotSpec* spec);

}  // namespace cspz
