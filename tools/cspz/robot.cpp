// cspz robot: describe the built-in robot, or write it as URDF for the URDF/KDL/FCL path.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "cspz/robot.h"

namespace cspz::tool {
namespace {

constexpr const char* kRobotFooter =
    R"(Writes the inchworm of doc/design.md as URDF: base link "foot", links link_1..link_N
(each capsule a cylinder plus two end spheres), tip link "free_foot"; the robot lies in the
base's x-z plane with z up. Sample it with
  cspz sample --urdf OUT --base foot --tip free_foot -o RAW.h5
which reproduces `cspz sample --robot inchworm --dof N` (doc/scene.md).)";

struct RobotArgs {
  int dof = 6;
  std::string urdf_out;
  bool json = false;
};

// Writes `text` to a temporary file beside `path`, then renames it into place.
Status write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::io_error("cannot create " + tmp);
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      return Status::io_error("cannot write " + tmp);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::io_error("cannot rename " + tmp + " to " + path);
  }
  return Status::ok();
}

int run_robot_inchworm(const RobotArgs& args) {
  InchwormParams params;
  params.links = args.dof;
  auto model = make_inchworm(params, Scene::default_scene());
  if (!model.is_ok()) {
    print_error("robot", "--dof " + std::to_string(args.dof) + ": " + model.status().message());
    return exit_code_for(model.status());
  }
  if (!args.urdf_out.empty()) {
    const Status st = write_file_atomically(args.urdf_out, inchworm_urdf(params));
    if (!st.is_ok()) {
      print_error("robot", st.message());
      return exit_code_for(st);
    }
  }
  if (args.json) {
    std::cout << nlohmann::json::parse((*model)->to_json()).dump(2) << "\n";
  } else if (args.urdf_out.empty()) {
    std::cout << "inchworm: " << args.dof << " joints, " << params.link_length << " m links, joints "
              << params.joint_min_deg << ".." << params.joint_max_deg
              << " degrees (--json for the model, --urdf to export)\n";
  }
  return 0;
}

CommandRegistration reg{
    "robot", 15, [](CLI::App& root, int& exit_code) {
      auto* cmd = root.add_subcommand("robot", "Describe the built-in robot or write it as URDF");
      cmd->require_subcommand(1);
      auto args = std::make_shared<RobotArgs>();
      auto* inch = cmd->add_subcommand("inchworm", "The inchworm climber of doc/design.md");
      inch->footer(kRobotFooter);
      inch->add_option("--dof", args->dof, "Joints (links), 1..8; the paper's range is 3..7")->capture_default_str();
      inch->add_option("--urdf", args->urdf_out, "Write the robot as URDF to this file");
      inch->add_flag("--json", args->json, "Print the model and its default scene as JSON on stdout");
      inch->callback([&exit_code, args] { exit_code = run_robot_inchworm(*args); });
    }};

}  // namespace
}  // namespace cspz::tool
