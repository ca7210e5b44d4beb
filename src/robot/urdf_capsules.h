// Capsule collision shapes in a URDF. urdfdom (Debian 12's 3.0) has no capsule geometry: it logs
// an error and drops such a collision element. cspz reads those elements itself, with tinyxml
// (the XML parser urdfdom uses), and hands urdfdom the document without them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cspz/status.h"
#include "robot/urdf_chain.h"

namespace cspz::detail {

struct UrdfWithoutCapsules {
  std::string urdf_text;                                      // the document without them
  std::map<std::string, std::vector<CollisionShape>> shapes;  // by link: its capsules (kCapsule)
};

// A capsule is `<collision><origin xyz=".." rpy=".."/><geometry><capsule radius="r"
// length="l"/></geometry></collision>`: a cylinder of radius r and length l along the origin
// frame's z axis, centred on it, with hemispherical caps (as FCL's Capsule). Errors: text that
// is not XML, a radius that is not positive and finite, a length that is negative or not finite,
// an origin whose xyz or rpy is not three finite numbers.
Result<UrdfWithoutCapsules> take_urdf_capsules(const std::string& urdf_text);

}  // namespace cspz::detail
