// A URDF robot: gravity torques through KDL's ChainDynParam, collisions through FCL between the
// chain's links (non-adjacent, not in the allowed pairs) and between moving links and the scene.
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/collision_geometry.h>
#include <fcl/math/bv/OBBRSS.h>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cspz/robot.h"
#include "robot/urdf_chain.h"

namespace cspz::detail {

inline constexpr double kUrdfGravity = 9.81;  // m/s^2, along the base frame's -z

// What the evaluators share: the chain and which shapes to test against which, joint by joint.
struct UrdfCollisionPlan {
  struct Shape {
    int link;  // index into UrdfChain::links
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    KDL::Frame origin;  // in the link's frame
  };
  struct SceneObject {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    KDL::Frame pose;   // in the base frame
    std::string name;  // "truss", "box 0", ...
  };
  std::vector<Shape> shapes;
  std::vector<SceneObject> scene;
  // pairs[j]: shape pairs first decided when joint j is placed (the later-moving link moves with
  // joint j); scene_pairs[j]: (shape, scene object) likewise.
  std::vector<std::vector<std::pair<int, int>>> pairs, scene_pairs;
  // Pairs between links fixed to the base: decided once.
  std::vector<std::pair<int, int>> static_pairs;
  // RobotModel::part_pairs() and, for each, its (shape, shape) pairs, or (shape, scene object)
  // pairs when it is with the scene.
  std::vector<PartPair> part_pairs;
  std::vector<std::vector<std::pair<int, int>>> part_shapes;
};

class UrdfRobot final : public RobotModel {
 public:
  // Builds the model; the errors of build_urdf_chain, plus an unknown torque joint or allowed
  // pair link.
  static Result<std::unique_ptr<RobotModel>> make(const UrdfRobotSpec& spec);

  int dof() const override { return static_cast<int>(chain_.joints.size()); }
  std::vector<Axis> default_axes(int64_t samples) const override;
  std::unique_ptr<ConfigEvaluator> make_evaluator(FieldKind kind) const override;
  std::string to_json() const override;
  const Scene& scene() const override { return spec_.scene; }
  std::vector<PartPair> part_pairs() const override { return plan_.part_pairs; }

 private:
  UrdfRobot(UrdfRobotSpec spec, UrdfChain chain) : spec_(std::move(spec)), chain_(std::move(chain)) {}

  UrdfRobotSpec spec_;  // torque_joint resolved to a name
  UrdfChain chain_;
  int torque_joint_ = 0;
  UrdfCollisionPlan plan_;
};

// Reads the "model": "urdf" form written by UrdfRobot::to_json.
Result<std::unique_ptr<RobotModel>> urdf_robot_from_json(const nlohmann::json& j);

// A mesh collision shape: FCL's bounding-volume hierarchy of its triangles.
using MeshGeometry = fcl::BVHModel<fcl::OBBRSSd>;

// A new geometry equal to `g` (any shape plan_urdf_collisions makes: sphere, box, cylinder,
// mesh, halfspace), for an evaluator to own. REQUIRES: g is one of those shapes.
std::shared_ptr<fcl::CollisionGeometryd> copy_geometry(const fcl::CollisionGeometryd& g);

// Builds the shape list and the per-joint pair lists. Errors: an allowed pair naming a link
// that is not on the chain.
Result<UrdfCollisionPlan> plan_urdf_collisions(const UrdfChain& chain, const UrdfRobotSpec& spec);

}  // namespace cspz::detail
