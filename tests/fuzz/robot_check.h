// What the robot targets check of a model that an input built: its JSON reads back as the same
// model, and it evaluates a configuration.
#pragma once

#include <string>
#include <vector>

#include "cspz/robot.h"
#include "fuzz_check.h"

namespace cspz::fuzz {

inline void check_model(const RobotModel& model) {
  const std::string text = model.to_json();
  const auto again = robot_from_json(text);
  CSPZ_FUZZ_CHECK(again && (*again)->to_json() == text);
  std::vector<double> q;
  for (const Axis& a : model.default_axes(3)) q.push_back(a.angle_deg(1));
  (void)model.is_forbidden(q);
}

}  // namespace cspz::fuzz
