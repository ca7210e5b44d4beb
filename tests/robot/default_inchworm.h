// The default inchworm of DESIGN.md §3 with `links` links in the default scene, for tests.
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

}  // namespace cspz::testing
