// cspz robot: describe the built-in robot or write it as URDF for the URDF/KDL/FCL path; describe
// a URDF chain, and check its link pairs over random poses as MoveIt's Setup Assistant does.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "command.h"
#include "cspz/collision_census.h"
#include "cspz/robot.h"
#include "robot_flags.h"

namespace cspz::tool {
namespace {

constexpr const char* kRobotFooter =
    R"(Writes the inchworm of doc/design.md as URDF: base link "foot", links link_1..link_N
(each capsule a cylinder plus two end spheres), tip link "free_foot"; the robot lies in the
base's x-z plane with z up. Sample it with
  cspz sample --urdf OUT --base foot --tip free_foot --scene TRUSS.json -o RAW.h5
where TRUSS.json is the inchworm's scene (doc/scene.md; a URDF robot has no obstacles unless
--scene gives them), which reproduces `cspz sample --robot inchworm --dof N`.)";

constexpr const char* kUrdfFooter =
    R"(With --urdf FILE --base LINK --tip LINK (and --srdf, --allow-pair, --scene, --torque-joint as
for cspz sample): describes the chain and what the SRDF gave. --check poses the chain at
--samples N random configurations (default 10000, uniform over the joint ranges, seeded by
--seed: the same every run) and at the zero pose (each joint at 0, or its nearest limit), and
classifies each pair of links with collision shapes as MoveIt's Setup Assistant does: Adjacent
(one joint apart, never checked), Default (touching at the zero pose), Always (touching in every
random pose), Never (in none); other pairs stay checked. It prints the classified pairs as an
SRDF fragment and as --allow-pair flags, and the forbidden fraction of the random poses as
given and with those pairs disabled.)";

struct RobotArgs {
  int dof = 6;
  std::string urdf_out;
  bool json = false;
};

// The most random poses --check takes (their contacts are held in memory, a byte a pair).
constexpr int64_t kMaxCheckPoses = 10'000'000;

struct UrdfArgs {
  RobotFlags robot;
  bool check = false;
  int64_t samples = 10000;
  uint64_t seed = 1;
  int threads = 0;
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

// Setup Assistant's reasons, in its order: Adjacent, Default, Always, Never; empty for a pair
// that touches in some random poses only.
std::string disable_reason(const PartPair& p, bool at_zero, int64_t touching, int64_t poses) {
  if (p.adjacent) return "Adjacent";
  if (at_zero) return "Default";
  if (touching == poses) return "Always";
  if (touching == 0) return "Never";
  return "";
}

Status run_check(const UrdfArgs& a, const RobotModel& model, nlohmann::json* out) {
  if (a.samples < 1 || a.samples > kMaxCheckPoses) {
    return Status::invalid_argument("--samples must lie in 1.." + std::to_string(kMaxCheckPoses));
  }
  const std::vector<Axis> axes = model.default_axes(2);
  CSPZ_ASSIGN_OR_RETURN(const CollisionCensus census,
                        collision_census(model, random_configurations(axes, a.samples, a.seed), a.threads));
  std::vector<double> zero;
  for (const Axis& ax : axes) zero.push_back(std::clamp(0.0, ax.min_deg, ax.max_deg));
  CSPZ_ASSIGN_OR_RETURN(const CollisionCensus at_zero, collision_census(model, zero, 1));

  nlohmann::json pairs = nlohmann::json::array(), scene = nlohmann::json::array(), flags = nlohmann::json::array();
  std::vector<uint8_t> disabled(census.pairs.size(), 0);
  std::string fragment;
  const auto poses = static_cast<double>(census.configurations);
  for (size_t i = 0; i < census.pairs.size(); ++i) {
    const PartPair& p = census.pairs[i];
    const int64_t touching = census.touching_count(i);
    if (p.with_scene) {
      scene.push_back({{"link", p.a}, {"object", p.b}, {"touching_fraction", touching / poses}});
      continue;
    }
    const std::string reason = disable_reason(p, at_zero.touching[i] != 0, touching, census.configurations);
    pairs.push_back({{"link1", p.a},
                     {"link2", p.b},
                     {"touching_fraction", touching / poses},
                     {"checked", p.checked},
                     {"reason", reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(reason)}});
    if (reason.empty()) continue;
    disabled[i] = 1;
    fragment += fmt::format("<disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>\n", p.a, p.b, reason);
    if (!p.adjacent) flags.push_back("--allow-pair " + p.a + "," + p.b);
  }
  *out = {{"samples", census.configurations},
          {"seed", a.seed},
          {"forbidden_fraction", census.forbidden() / poses},
          {"forbidden_fraction_disabled", census.forbidden(disabled) / poses},
          {"pairs", pairs},
          {"scene_pairs", scene},
          {"srdf_fragment", fragment},
          {"allow_pair_flags", flags}};
  return Status::ok();
}

void print_check(const UrdfArgs& a, const nlohmann::json& j) {
  std::cout << fmt::format("{} random poses (seed {}) of the chain from {} to {}\n", j["samples"].get<int64_t>(),
                           a.seed, a.robot.base, a.robot.tip);
  std::cout << fmt::format("forbidden: {:.2f}% as given, {:.2f}% with the pairs below disabled\n",
                           100 * j["forbidden_fraction"].get<double>(),
                           100 * j["forbidden_fraction_disabled"].get<double>());
  std::cout << "SRDF fragment:\n" << j["srdf_fragment"].get<std::string>();
  std::cout << "flags:";
  for (const auto& f : j["allow_pair_flags"]) std::cout << " " << f.get<std::string>();
  std::cout << "\n";
}

int run_robot_urdf(const UrdfArgs& a) {
  auto fail = [](const Status& st) {
    print_error("robot", st.message());
    return exit_code_for(st);
  };
  if (a.robot.urdf.empty()) return fail(Status::invalid_argument("give --urdf FILE, or the subcommand inchworm"));
  Result<BuiltRobot> robot = build_robot(a.robot);
  if (!robot.is_ok()) return fail(robot.status());
  const RobotModel& model = *robot->model;
  if (robot->srdf) print_note("robot", srdf_summary(a.robot.srdf, *robot->srdf));
  const std::vector<PartPair> part_pairs = model.part_pairs();
  nlohmann::json j{{"joints", model.dof()},
                   {"torque_joint", nlohmann::json::parse(model.to_json())["torque_joint"]},
                   {"part_pairs", part_pairs.size()},
                   {"checked_pairs",
                    std::count_if(part_pairs.begin(), part_pairs.end(), [](const PartPair& p) { return p.checked; })},
                   {"scene", nlohmann::json::parse(model.scene().to_json())}};
  if (robot->srdf) j["srdf"] = srdf_json(a.robot.srdf, *robot->srdf);
  if (a.check) {
    nlohmann::json check;
    const Status st = run_check(a, model, &check);
    if (!st.is_ok()) return fail(st);
    j["check"] = check;
  }
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("{} to {}: {} joints, torque joint {}, {} of {} part pairs checked, scene: {}\n",
                           a.robot.base, a.robot.tip, model.dof(), j["torque_joint"].get<std::string>(),
                           j["checked_pairs"].get<int64_t>(), part_pairs.size(), model.scene().describe());
  if (a.check) print_check(a, j["check"]);
  return 0;
}

CommandRegistration reg{
    "robot", 15, [](CLI::App& root, int& exit_code) {
      auto* cmd = root.add_subcommand(
          "robot", "Describe the built-in robot or write it as URDF; describe or --check a URDF chain");
      cmd->require_subcommand(0, 1);
      cmd->footer(kUrdfFooter);
      auto args = std::make_shared<RobotArgs>();
      auto urdf = std::make_shared<UrdfArgs>();
      add_robot_flags(*cmd, urdf->robot, /*builtin=*/false);
      cmd->add_flag("--check", urdf->check, "Classify the chain's link pairs over random poses (see below)");
      cmd->add_option("--samples", urdf->samples, "--check: random poses")->capture_default_str();
      cmd->add_option("--seed", urdf->seed, "--check: the random poses' seed")->capture_default_str();
      cmd->add_option("--threads", urdf->threads, "--check: worker threads (0: one per core)")->capture_default_str();
      cmd->add_flag("--json", urdf->json, "Print the description (and the check) as JSON on stdout");
      auto* inch = cmd->add_subcommand("inchworm", "The inchworm climber of doc/design.md");
      inch->footer(kRobotFooter);
      inch->add_option("--dof", args->dof, "Joints (links), 1..8; the paper's range is 3..7")->capture_default_str();
      inch->add_option("--urdf", args->urdf_out, "Write the robot as URDF to this file");
      inch->add_flag("--json", args->json, "Print the model and its default scene as JSON on stdout");
      inch->callback([&exit_code, args] { exit_code = run_robot_inchworm(*args); });
      cmd->callback([&exit_code, cmd, urdf] {
        if (cmd->get_subcommands().empty()) exit_code = run_robot_urdf(*urdf);
      });
    }};

}  // namespace
}  // namespace cspz::tool
