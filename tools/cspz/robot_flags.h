// The flags that name a robot, shared by `cspz sample`, `cspz compress` and `cspz robot`: the
// built-in inchworm (--robot inchworm --dof N) or a URDF chain (--urdf FILE --base LINK --tip
// LINK, --torque-joint, --allow-pair, --srdf, --package-path), and the scene (--scene FILE; by default the
// inchworm's truss and box, and no obstacles for a URDF robot).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cspz/robot.h"
#include "cspz/srdf.h"

namespace cspz::tool {

struct RobotFlags {
  std::string robot;  // "inchworm" or empty
  int dof = 6;
  std::string urdf, base, tip, torque_joint, srdf, scene, package_path;
  std::vector<std::string> allow_pairs;

  bool given() const { return !robot.empty() || !urdf.empty(); }
};

// Adds the flags to `cmd`: --robot and --dof when `builtin`, the URDF flags and --scene always.
void add_robot_flags(CLI::App& cmd, RobotFlags& flags, bool builtin);

struct BuiltRobot {
  std::unique_ptr<RobotModel> model;
  std::optional<SrdfPairs> srdf;  // what --srdf gave
};

// Builds the model the flags name. Errors name the flag (--dof 9, --allow-pair X) or the file.
Result<BuiltRobot> build_robot(const RobotFlags& flags);

// What --srdf gave, for stderr, one line: "--srdf F: K disabled pairs kept, M ignored (why)".
std::string srdf_summary(const std::string& srdf_path, const SrdfPairs& pairs);
// The same for --json: {"file", "kept": [[link1, link2, reason]...], "ignored": [{link1, link2,
// reason, why}...]}.
nlohmann::json srdf_json(const std::string& srdf_path, const SrdfPairs& pairs);

}  // namespace cspz::tool
