#include "robot_flags.h"

#include "cspz/urdf_files.h"

namespace cspz::tool {
namespace {

Result<std::pair<std::string, std::string>> parse_pair(const std::string& pair) {
  const size_t comma = pair.find(',');
  if (comma == std::string::npos || comma == 0 || comma + 1 == pair.size() ||
      pair.find(',', comma + 1) != std::string::npos) {
    return Status::invalid_argument("--allow-pair " + pair + ": expected LINK,LINK");
  }
  return std::make_pair(pair.substr(0, comma), pair.substr(comma + 1));
}

Result<BuiltRobot> build_urdf(const RobotFlags& f, const Scene& scene) {
  if (f.base.empty() || f.tip.empty()) return Status::invalid_argument("--urdf needs --base LINK and --tip LINK");
  UrdfRobotSpec spec;
  spec.base_link = f.base;
  spec.tip_link = f.tip;
  spec.torque_joint = f.torque_joint;
  spec.scene = scene;
  for (const std::string& pair : f.allow_pairs) {
    CSPZ_ASSIGN_OR_RETURN(auto p, parse_pair(pair));
    spec.allowed_pairs.push_back(std::move(p));
  }
  BuiltRobot built;
  CSPZ_ASSIGN_OR_RETURN(built.srdf, read_urdf_files({f.urdf, f.package_path, f.srdf}, &spec));
  Result<std::unique_ptr<RobotModel>> m = make_urdf_robot(spec);
  if (!m.is_ok()) return m.status().with_context(f.urdf);
  built.model = std::move(*m);
  return built;
}

}  // namespace

void add_robot_flags(CLI::App& cmd, RobotFlags& f, bool builtin) {
  if (builtin) {
    cmd.add_option("--robot", f.robot, "Built-in robot: inchworm");
    cmd.add_option("--dof", f.dof, "Inchworm joints, 1..8 (the paper: 3..7)")->capture_default_str();
  }
  cmd.add_option("--urdf", f.urdf, "URDF file of a serial robot");
  cmd.add_option("--base", f.base, "URDF: the chain's base link (fixed)");
  cmd.add_option("--tip", f.tip, "URDF: the chain's tip link");
  cmd.add_option("--torque-joint", f.torque_joint, "URDF: the joint whose torque is tau1");
  cmd.add_option("--allow-pair", f.allow_pairs, "URDF: LINK,LINK never checked for collision (repeatable)");
  cmd.add_option("--package-path", f.package_path,
                 "URDF: where package://NAME/... meshes are read from (DIR/NAME/...); other relative mesh paths are "
                 "read beside the URDF. The meshes travel in the robot model");
  cmd.add_option("--srdf", f.srdf,
                 "URDF: SRDF file whose disable_collisions pairs on the chain are never checked (others are ignored, "
                 "with a message)");
  cmd.add_option("--scene", f.scene,
                 "Scene JSON file (doc/scene.md); default: the inchworm's truss and box, none for a URDF robot");
}

Result<BuiltRobot> build_robot(const RobotFlags& f) {
  if (f.robot.empty() == f.urdf.empty()) return Status::invalid_argument("give exactly one of --robot and --urdf");
  Scene scene = f.robot.empty() ? Scene{} : Scene::default_scene();
  if (!f.scene.empty()) {
    CSPZ_ASSIGN_OR_RETURN(scene, load_scene_file(f.scene));
  }
  if (!f.urdf.empty()) return build_urdf(f, scene);
  if (f.robot != "inchworm")
    return Status::invalid_argument("--robot " + f.robot + ": the built-in robot is 'inchworm'");
  if (!f.base.empty() || !f.tip.empty() || !f.torque_joint.empty() || !f.allow_pairs.empty() || !f.srdf.empty() ||
      !f.package_path.empty()) {
    return Status::invalid_argument(
        "--base, --tip, --torque-joint, --allow-pair, --srdf and --package-path need --urdf");
  }
  InchwormParams p;
  p.links = f.dof;
  Result<std::unique_ptr<RobotModel>> m = make_inchworm(p, scene);
  if (!m.is_ok()) return m.status().with_context("--dof " + std::to_string(f.dof));
  BuiltRobot built;
  built.model = std::move(*m);
  return built;
}

std::string srdf_summary(const std::string& srdf_path, const SrdfPairs& pairs) {
  std::string s = "--srdf " + srdf_path + ": " + std::to_string(pairs.kept.size()) + " disabled pairs kept, " +
                  std::to_string(pairs.ignored.size()) + " ignored";
  // The reasons, each with how many pairs it covers, in the order first met.
  std::vector<std::string> whys;
  std::map<std::string, int> count;
  for (const SrdfIgnoredPair& p : pairs.ignored) {
    if (count[p.why]++ == 0) whys.push_back(p.why);
  }
  for (size_t i = 0; i < whys.size(); ++i) {
    s += (i == 0 ? " (" : "; ") + std::to_string(count[whys[i]]) + ": " + whys[i];
  }
  return s + (whys.empty() ? "" : ")");
}

nlohmann::json srdf_json(const std::string& srdf_path, const SrdfPairs& pairs) {
  nlohmann::json kept = nlohmann::json::array(), ignored = nlohmann::json::array();
  for (const SrdfDisabledPair& p : pairs.kept) kept.push_back({p.link1, p.link2, p.reason});
  for (const SrdfIgnoredPair& p : pairs.ignored) {
    ignored.push_back({{"link1", p.pair.link1}, {"link2", p.pair.link2}, {"reason", p.pair.reason}, {"why", p.why}});
  }
  return {{"file", srdf_path}, {"kept", kept}, {"ignored", ignored}};
}

}  // namespace cspz::tool
