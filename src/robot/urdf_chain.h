// A URDF's base-to-tip chain as cspz uses it: a KDL chain built from urdfdom's model (we build
// it ourselves; Debian's kdl_parser needs ROS 1), the movable joints with their limits, and the
// links along the chain with their collision primitives.
#pragma once

#include <urdf_model/model.h>
#include <kdl/chain.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cspz/robot.h"
#include "cspz/status.h"

namespace cspz::detail {

// One collision element of a link, posed in the link's frame.
struct CollisionShape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule, kMesh };
  Kind kind = Kind::kSphere;
  // sphere: radius; box: x, y, z edges; cylinder and capsule: radius, length (along z); mesh:
  // the x, y, z scale
  double size[3] = {0, 0, 0};
  std::shared_ptr<const TriangleMesh> mesh;  // kMesh: its triangles, in the mesh file's units
  KDL::Frame origin;
};

struct ChainLink {
  std::string name;
  // The link moves with movable joints 0..moved_by - 1; 0 when it is fixed to the base.
  int moved_by = 0;
  std::vector<CollisionShape> shapes;
};

struct MovableJoint {
  std::string name;
  double min_deg = -180, max_deg = 180;  // from the URDF limits; a continuous joint spans -180..180
};

struct UrdfChain {
  KDL::Chain chain;                  // segment k carries links[k + 1]
  std::vector<MovableJoint> joints;  // base to tip
  std::vector<ChainLink> links;      // links[0] is the base; link i > 0 is the tip of segment i - 1
};

// Parses `urdf_text` with urdfdom, its capsule collision elements taken out first
// (urdf_capsules.h) and, when `capsules` is given, put there by link. The error quotes urdfdom's
// first message, also when urdfdom logged an error and went on without what it could not read.
Result<std::shared_ptr<urdf::ModelInterface>> parse_urdf(
    const std::string& urdf_text, std::map<std::string, std::vector<CollisionShape>>* capsules = nullptr);

// The links from `base` down to `tip`, base first. Errors: an unknown link, tip not below base,
// links whose parents form a cycle.
Result<std::vector<urdf::LinkConstSharedPtr>> chain_path(const urdf::ModelInterface& model, const std::string& base,
                                                         const std::string& tip);

// Parses `urdf_text` and builds the chain from `base` down to `tip`, its mesh shapes from
// `meshes` (UrdfRobotSpec::meshes). Errors name the link, joint or shape: unknown link, tip not
// below base, a prismatic/floating/planar joint, a revolute joint with an empty range, a mesh
// that `meshes` lacks or that is not a valid triangle mesh, a chain without movable joints.
Result<UrdfChain> build_urdf_chain(const std::string& urdf_text, const std::string& base, const std::string& tip,
                                   const std::map<std::string, TriangleMesh>& meshes);

}  // namespace cspz::detail
