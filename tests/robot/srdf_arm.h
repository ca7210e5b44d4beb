// A Panda-like arm for the SRDF tests, written here: 4 revolute joints, links made of cylinders
// and spheres, a hand and a finger fixed below the tip (off the base-to-tip chain), and an SRDF
// whose disable_collisions name pairs on the chain and off it. As on the Panda, two links two
// joints apart (l2 and l4) touch in every pose: l2's end sphere (radius 0.07) sits on joint 3, l3 is
// short, and l4's cylinder starts at joint 4, 0.05 m from joint 3.
//
// independent_forbidden() is a second implementation of the model's collision check: forward
// kinematics by Eigen from the numbers below, FCL called directly on the shapes.
#pragma once

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Geometry>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace cspz::testing {

inline const char* kSrdfArmUrdf = R"(<?xml version="1.0"?>
<robot name="arm4">
  <link name="base">
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="1" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0 0 0.15"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.7" effort="1" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
    <collision><origin xyz="0.3 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="1" velocity="1"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.025 0 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><origin xyz="0.025 0 0"/><geometry><box size="0.05 0.06 0.06"/></geometry></collision>
  </link>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/><origin xyz="0.05 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="1" velocity="1"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
    <collision><origin xyz="0.2 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="l4"/><child link="hand"/><origin xyz="0.25 0 0"/>
  </joint>
  <link name="hand">
    <collision><geometry><box size="0.04 0.1 0.04"/></geometry></collision>
  </link>
  <joint name="finger_joint" type="fixed">
    <parent link="hand"/><child link="finger"/><origin xyz="0.04 0 0"/>
  </joint>
  <link name="finger">
    <collision><geometry><box size="0.04 0.02 0.02"/></geometry></collision>
  </link>
</robot>
)";

// 3 pairs on the chain base .. l4, 3 that name hand or finger.
inline const char* kSrdfArmSrdf = R"(<?xml version="1.0"?>
<robot name="arm4">
  <group name="arm"><chain base_link="base" tip_link="l4"/></group>
  <disable_collisions link1="base" link2="l1" reason="Adjacent"/>
  <disable_collisions link1="l1" link2="l2" reason="Adjacent"/>
  <disable_collisions link1="l4" link2="l2" reason="Default"/>
  <disable_collisions link1="l4" link2="hand" reason="Adjacent"/>
  <disable_collisions link1="hand" link2="finger" reason="Adjacent"/>
  <disable_collisions link1="finger" link2="l3" reason="Never"/>
</robot>
)";

inline constexpr int kSrdfArmKept = 3, kSrdfArmIgnored = 3;

// The chain's links, base first, each a list of shapes in its frame.
struct ArmShape {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d origin;
};

inline Eigen::Isometry3d arm_pose(double x, double y, double z, double pitch = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  t.rotate(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  return t;
}

inline std::vector<std::vector<ArmShape>> arm_links() {
  const double half_pi = std::numbers::pi / 2;
  auto sphere = [](double r) { return std::make_shared<fcl::Sphered>(r); };
  auto cylinder = [](double r, double l) { return std::make_shared<fcl::Cylinderd>(r, l); };
  return {
      {{cylinder(0.06, 0.1), arm_pose(0, 0, 0.05)}},
      {{cylinder(0.05, 0.3), arm_pose(0, 0, 0.15)}},
      {{sphere(0.06), arm_pose(0, 0, 0)},
       {cylinder(0.04, 0.3), arm_pose(0.15, 0, 0, half_pi)},
       {sphere(0.07), arm_pose(0.3, 0, 0)}},
      {{std::make_shared<fcl::Boxd>(0.05, 0.06, 0.06), arm_pose(0.025, 0, 0)}},
      {{cylinder(0.03, 0.2), arm_pose(0.1, 0, 0, half_pi)}, {sphere(0.04), arm_pose(0.2, 0, 0)}},
  };
}

// The links' frames in the base frame at q (degrees).
inline std::vector<Eigen::Isometry3d> arm_frames(const std::vector<double>& q_deg) {
  auto turn = [&](int j, const Eigen::Vector3d& axis) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.rotate(Eigen::AngleAxisd(q_deg[static_cast<size_t>(j)] * std::numbers::pi / 180, axis));
    return t;
  };
  std::vector<Eigen::Isometry3d> f{Eigen::Isometry3d::Identity()};
  f.push_back(f[0] * arm_pose(0, 0, 0.1) * turn(0, Eigen::Vector3d::UnitZ()));
  f.push_back(f[1] * arm_pose(0, 0, 0.3) * turn(1, Eigen::Vector3d::UnitY()));
  f.push_back(f[2] * arm_pose(0.3, 0, 0) * turn(2, Eigen::Vector3d::UnitY()));
  f.push_back(f[3] * arm_pose(0.05, 0, 0) * turn(3, Eigen::Vector3d::UnitZ()));
  return f;
}

// Whether chain links a and b (0 = base .. 4 = l4) touch at q.
inline bool arm_links_touch(const std::vector<std::vector<ArmShape>>& links, const std::vector<Eigen::Isometry3d>& f,
                            int a, int b) {
  for (const ArmShape& sa : links[static_cast<size_t>(a)]) {
    for (const ArmShape& sb : links[static_cast<size_t>(b)]) {
      const fcl::CollisionObjectd oa(sa.geometry, f[static_cast<size_t>(a)] * sa.origin);
      const fcl::CollisionObjectd ob(sb.geometry, f[static_cast<size_t>(b)] * sb.origin);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(&oa, &ob, request, result);
      if (result.isCollision()) return true;
    }
  }
  return false;
}

// The model's answer, independently: links two or more apart on the chain, except the pairs in
// `allowed` (chain indices), touch.
inline bool independent_forbidden(const std::vector<double>& q_deg, const std::vector<std::pair<int, int>>& allowed) {
  const auto links = arm_links();
  const auto f = arm_frames(q_deg);
  for (int a = 0; a < 5; ++a) {
    for (int b = a + 2; b < 5; ++b) {
      bool skip = false;
      for (const auto& p : allowed) skip = skip || (p == std::make_pair(a, b));
      if (!skip && arm_links_touch(links, f, a, b)) return true;
    }
  }
  return false;
}

}  // namespace cspz::testing
