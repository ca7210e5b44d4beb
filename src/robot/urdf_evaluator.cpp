#include "robot/urdf_evaluator.h"

#include <fcl/narrowphase/collision.h>
#include <cmath>
#include <limits>

#include "robot/box_walk.h"

namespace cspz::detail {
namespace {

fcl::Transform3d to_fcl(const KDL::Frame& f) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

}  // namespace

UrdfEvaluator::UrdfEvaluator(const UrdfChain& chain, const UrdfCollisionPlan& plan, int torque_joint, FieldKind kind)
    : chain_(chain),
      plan_(plan),
      torque_joint_(torque_joint),
      kind_(kind),
      kinematics_(chain.chain),
      dynamics_(kinematics_, KDL::Vector(0, 0, -kUrdfGravity)),
      q_(kinematics_.getNrOfJoints()),
      gravity_(kinematics_.getNrOfJoints()),
      frames_(chain.links.size(), KDL::Frame::Identity()),
      segments_of_joint_(chain.joints.size()),
      shapes_of_link_(chain.links.size()) {
  const auto segments = static_cast<int>(kinematics_.getNrOfSegments());
  int movable = 0;
  for (int s = 0; s < segments; ++s) {
    const bool moves = kinematics_.getSegment(static_cast<unsigned>(s)).getJoint().getType() != KDL::Joint::Fixed;
    segment_joint_.push_back(moves ? movable++ : -1);
    const int moved_by = chain.links[static_cast<size_t>(s + 1)].moved_by;
    if (moved_by == 0) {
      frames_[static_cast<size_t>(s + 1)] =
          frames_[static_cast<size_t>(s)] * kinematics_.getSegment(static_cast<unsigned>(s)).pose(0.0);
    } else {
      segments_of_joint_[static_cast<size_t>(moved_by - 1)].push_back(s);
    }
  }
  for (size_t i = 0; i < plan.shapes.size(); ++i) {
    shapes_.emplace_back(copy_geometry(*plan.shapes[i].geometry));
    shapes_of_link_[static_cast<size_t>(plan.shapes[i].link)].push_back(static_cast<int>(i));
  }
  for (const auto& o : plan.scene) {
    scene_.emplace_back(copy_geometry(*o.geometry), to_fcl(o.pose));
    scene_.back().computeAABB();
  }
  for (size_t l = 0; l < chain.links.size(); ++l) {
    if (chain.links[l].moved_by == 0) pose_link_shapes(static_cast<int>(l));
  }
  for (const auto& [a, b] : plan.static_pairs) {
    static_forbidden_ = static_forbidden_ || collide(shapes_[static_cast<size_t>(a)], shapes_[static_cast<size_t>(b)]);
  }
}

void UrdfEvaluator::pose_link_shapes(int link) {
  for (int s : shapes_of_link_[static_cast<size_t>(link)]) {
    fcl::CollisionObjectd& o = shapes_[static_cast<size_t>(s)];
    o.setTransform(to_fcl(frames_[static_cast<size_t>(link)] * plan_.shapes[static_cast<size_t>(s)].origin));
    o.computeAABB();
  }
}

bool UrdfEvaluator::collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  if (!a.getAABB().overlap(b.getAABB())) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

void UrdfEvaluator::move_links(int joint) {
  for (int s : segments_of_joint_[static_cast<size_t>(joint)]) {
    const int j = segment_joint_[static_cast<size_t>(s)];
    const double qs = j < 0 ? 0.0 : q_(static_cast<unsigned>(j));
    frames_[static_cast<size_t>(s + 1)] =
        frames_[static_cast<size_t>(s)] * kinematics_.getSegment(static_cast<unsigned>(s)).pose(qs);
    pose_link_shapes(s + 1);
  }
}

bool UrdfEvaluator::place_radians(int joint, double q, bool prefix_forbidden) {
  q_(static_cast<unsigned>(joint)) = q;
  // Torques depend on q alone: a forbidden prefix needs no frames or collision checks.
  if (prefix_forbidden) return true;
  move_links(joint);
  if (joint == 0 && static_forbidden_) return true;
  for (const auto& [a, o] : plan_.scene_pairs[static_cast<size_t>(joint)]) {
    if (collide(shapes_[static_cast<size_t>(a)], scene_[static_cast<size_t>(o)])) return true;
  }
  for (const auto& [a, b] : plan_.pairs[static_cast<size_t>(joint)]) {
    if (collide(shapes_[static_cast<size_t>(a)], shapes_[static_cast<size_t>(b)])) return true;
  }
  return false;
}

Status UrdfEvaluator::contacts(std::span<const double> q_deg, std::span<uint8_t> touching) {
  for (size_t j = 0; j < chain_.joints.size(); ++j) {
    q_(static_cast<unsigned>(j)) = radians(q_deg[j]);
    move_links(static_cast<int>(j));
  }
  for (size_t p = 0; p < plan_.part_pairs.size(); ++p) {
    const auto& others = plan_.part_pairs[p].with_scene ? scene_ : shapes_;
    bool touch = false;
    for (const auto& [a, b] : plan_.part_shapes[p]) {
      touch = touch || collide(shapes_[static_cast<size_t>(a)], others[static_cast<size_t>(b)]);
    }
    touching[p] = touch ? 1 : 0;
  }
  return Status::ok();
}

double UrdfEvaluator::value() {
  if (dynamics_.JntToGravity(q_, gravity_) < 0) {
    if (status_.is_ok()) status_ = Status::internal("KDL could not compute the gravity torques");
    return std::numeric_limits<double>::quiet_NaN();
  }
  const int n = static_cast<int>(gravity_.rows());
  switch (kind_) {
    case FieldKind::kTau1:
      return gravity_(static_cast<unsigned>(torque_joint_));
    case FieldKind::kMaxTorque: {
      double m = 0;
      for (int i = 0; i < n; ++i) m = std::max(m, std::abs(gravity_(static_cast<unsigned>(i))));
      return m;
    }
    case FieldKind::kEffort: {
      double e = 0;
      for (int i = 0; i < n; ++i) e += gravity_(static_cast<unsigned>(i)) * gravity_(static_cast<unsigned>(i));
      return e;
    }
  }
  return 0;
}

float UrdfEvaluator::leaf_value() { return static_cast<float>(value()); }

Status UrdfEvaluator::evaluate(std::span<const double> q_deg, double* value_out, bool* forbidden) {
  bool f = false;
  for (size_t j = 0; j < chain_.joints.size(); ++j) f = place_radians(static_cast<int>(j), radians(q_deg[j]), f);
  *value_out = value();
  *forbidden = f;
  return status_;
}

Status UrdfEvaluator::evaluate_box(const Grid& grid, const IndexBox& box, std::span<float> field,
                                   std::span<uint8_t> forbidden) {
  bind_grid(grid);
  walk_box(grid.rank(), box, *this, field.data(), forbidden.data());
  return status_;
}

void UrdfEvaluator::bind_grid(const Grid& grid) {
  radians_.build(grid, [](double q) { return q; });
}

bool UrdfEvaluator::forbidden_voxel(const Coord& voxel) {
  return walk_voxel_forbidden(static_cast<int>(chain_.joints.size()), voxel, *this);
}

}  // namespace cspz::detail
