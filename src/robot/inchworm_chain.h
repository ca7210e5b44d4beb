// The inchworm's kinematic chain, placed one link at a time: the incremental forward
// kinematics, torques and capsule tests behind the inchworm model.
#pragma once

#include <algorithm>
#include <vector>

#include "cspz/robot.h"
#include "robot/planar_geometry.h"

namespace cspz::detail {

class InchwormChain {
 public:
  // REQUIRES: params.validate() is ok.
  InchwormChain(const InchwormParams& params, const Scene& scene);

  int links() const { return n_; }
  // Places link k (0-based) turned by the relative angle whose cosine and sine are (c, s).
  // REQUIRES: links 0..k-1 are placed.
  void place(int k, double c, double s);
  // Whether link k's capsule reaches the truss, comes within the radius of a box, or overlaps
  // an earlier non-adjacent link's capsule. REQUIRES: links 0..k are placed.
  bool link_collides(int k) const;
  // The parts of link_collides: link k's capsule reaches the truss (false when there is none);
  // comes within the radius of box b; overlaps link j's capsule (j < k; adjacent capsules, which
  // share a joint, always do). REQUIRES: links 0..k are placed.
  bool touches_truss(int k) const { return has_truss_ && std::min(p_[k].x, p_[k + 1].x) < truss_limit_; }
  bool touches_box(int k, int b) const { return segment_near_box(p_[k], p_[k + 1], boxes_[b], radius_); }
  bool touches_link(int k, int j) const;
  int boxes() const { return static_cast<int>(boxes_.size()); }
  // REQUIRES: every link is placed.
  double value(FieldKind kind) const;
  // Joint position i: P_0 is joint 1, P_n the free foot's tip. REQUIRES: links 0..i-1 placed.
  Vec2 joint(int i) const { return p_[i]; }

 private:
  // The torque a motor at joint i (0-based) exerts to hold the links after it.
  double torque(int i) const;

  int n_;
  double length_, radius_, gravity_;
  bool has_truss_;
  double truss_limit_;  // a capsule reaches the truss when an endpoint's x is below this
  double self_limit2_;  // (2 r)^2: non-adjacent capsules overlap below this squared distance
  double near_mid2_;    // (L + 2 r)^2: capsules whose midpoints are farther apart cannot overlap
  std::vector<Box2> boxes_;
  double link_mass_;
  double end_mass_[kInchwormMaxLinks];        // the mass at link k's far end: a servo or the foot
  double mass_after_[kInchwormMaxLinks + 1];  // mass on links k.. (what joint k carries)
  // Invariant after place(k): p_[0..k+1], d_[0..k], mid_[0..k], moment_[0..k+1] are current.
  Vec2 p_[kInchwormMaxLinks + 1];
  Vec2 d_[kInchwormMaxLinks];
  Vec2 mid_[kInchwormMaxLinks];
  double moment_[kInchwormMaxLinks + 1];  // sum of m x over the masses of links 0..k-1
};

}  // namespace cspz::detail
