// The default inchworm of doc/design.md with `links` links in the default scene, for tests: the
// built-in model, and the same robot written as URDF and rebuilt through urdfdom, KDL and FCL.
#pragma once

#include <memory>

#include "cspz/robot.h"
#include "cspz/scene.h"

namespace cspz::testing {

inline std::unique_ptr<RobotModel> default_inchworm(int links) {
  InchwormParams p;
  p.links = links;
  return make_inchworm(p, Scene::default_scene()).value();
}

inline UrdfRobotSpec urdf_inchworm_spec(int links) {
  InchwormParams p;
  p.links = links;
  UrdfRobotSpec spec;
  spec.urdf_text = inchworm_urdf(p);
  spec.base_link = "foot";
  spec.tip_link = "free_foot";
  spec.scene = Scene::default_scene();  // the built-in inchworm's (a URDF robot's default has no obstacles)
  return spec;
}

inline std::unique_ptr<RobotModel> urdf_inchworm(int links) {
  return make_urdf_robot(urdf_inchworm_spec(links)).value();
}

}  // namespace cspz::testing
