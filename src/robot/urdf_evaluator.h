// Per-thread evaluation of a URDF robot: KDL solver scratch, link frames and FCL objects.
//
// Invariant: an evaluator writes to nothing that another evaluator reads. KDL::Joint::pose
// caches its last angle and pose in mutable members, and FCL's CollisionObject constructor
// recomputes its geometry's local AABB, so an evaluator evaluates its own copy of the KDL
// chain and its own copies of the FCL geometries; the shared UrdfChain and UrdfCollisionPlan are
// only read. (Sharing the chain let one thread's joint pose leak into another's configuration,
// which made the sampler's mask and torques depend on the thread count.)
#pragma once

#include <fcl/narrowphase/collision_object.h>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <memory>
#include <vector>

#include "cspz/robot.h"
#include "robot/sample_table.h"
#include "robot/urdf_model.h"

namespace cspz::detail {

class UrdfEvaluator final : public ConfigEvaluator {
 public:
  // The chain and plan must outlive the evaluator; they are only read, so any number of
  // evaluators on any threads may share them.
  UrdfEvaluator(const UrdfChain& chain, const UrdfCollisionPlan& plan, int torque_joint, FieldKind kind);

  Status evaluate(std::span<const double> q_deg, double* value, bool* forbidden) override;
  Status evaluate_box(const Grid& grid, const IndexBox& box, std::span<float> field,
                      std::span<uint8_t> forbidden) override;
  void bind_grid(const Grid& grid) override;
  bool forbidden_voxel(const Coord& voxel) override;
  Status contacts(std::span<const double> q_deg, std::span<uint8_t> touching) override;

  // The BoxWalk walker.
  bool place(int joint, int64_t sample, bool prefix_forbidden) {
    return place_radians(joint, radians_.at(joint, sample), prefix_forbidden);
  }
  float leaf_value();

 private:
  // Sets joint j; when the prefix is not yet forbidden, moves the links that joint j moves and
  // checks the pairs it decides. Returns whether the configuration is forbidden through joint j.
  bool place_radians(int joint, double q, bool prefix_forbidden);
  // Poses the links that joint j moves, at the angles in q_.
  void move_links(int joint);
  bool collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b);
  void pose_link_shapes(int link);
  double value();

  const UrdfChain& chain_;
  const UrdfCollisionPlan& plan_;
  const int torque_joint_;
  const FieldKind kind_;
  const KDL::Chain kinematics_;  // this evaluator's copy of chain_.chain (see the invariant)
  KDL::ChainDynParam dynamics_;  // refers to kinematics_, declared before it
  KDL::JntArray q_, gravity_;
  Status status_;
  std::vector<KDL::Frame> frames_;                   // per link, in the base frame
  std::vector<std::vector<int>> segments_of_joint_;  // segments whose tip moves with joint j alone
  std::vector<int> segment_joint_;                   // the movable joint of each segment, or -1
  std::vector<std::vector<int>> shapes_of_link_;
  std::vector<fcl::CollisionObjectd> shapes_, scene_;
  bool static_forbidden_ = false;
  SampleTable<double> radians_;
};

}  // namespace cspz::detail
