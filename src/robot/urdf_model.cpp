#include "robot/urdf_model.h"

#include <cmath>
#include <cstdint>
#include <kdl/chaindynparam.hpp>

#include "container/json_fields.h"
#include "robot/sample_table.h"
#include "robot/scene_json.h"
#include "robot/urdf_evaluator.h"

namespace cspz {
namespace detail {
namespace {

// The first joint whose gravity torque is not identically zero, judged on a fixed set of
// configurations spread over the joint ranges (a vertical first axis carries no torque at any).
int first_loaded_joint(const UrdfChain& chain) {
  KDL::ChainDynParam dynamics(chain.chain, KDL::Vector(0, 0, -kUrdfGravity));
  const unsigned n = chain.chain.getNrOfJoints();
  KDL::JntArray q(n), g(n);
  std::vector<double> peak(n, 0.0);
  constexpr int kProbes = 24;
  for (int p = 0; p < kProbes; ++p) {
    for (unsigned j = 0; j < n; ++j) {
      // A low-discrepancy walk through each joint's range, different per joint.
      const double t = std::fmod(0.5 + (p + 1) * (0.6180339887498949 + 0.1 * j), 1.0);
      const MovableJoint& mj = chain.joints[j];
      q(j) = radians(mj.min_deg + t * (mj.max_deg - mj.min_deg));
    }
    if (dynamics.JntToGravity(q, g) < 0) continue;
    for (unsigned j = 0; j < n; ++j) peak[j] = std::max(peak[j], std::abs(g(j)));
  }
  for (unsigned j = 0; j < n; ++j) {
    if (peak[j] > 1e-9) return static_cast<int>(j);
  }
  return 0;
}

// The model's JSON (to_json).
nlohmann::json spec_json(const UrdfRobotSpec& spec) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& [a, b] : spec.allowed_pairs) pairs.push_back({a, b});
  nlohmann::json meshes = nlohmann::json::object();
  for (const auto& [name, m] : spec.meshes) meshes[name] = {{"vertices", m.vertices}, {"triangles", m.triangles}};
  return nlohmann::json{{"model", "urdf"},
                        {"urdf", spec.urdf_text},
                        {"base", spec.base_link},
                        {"tip", spec.tip_link},
                        {"torque_joint", spec.torque_joint},
                        {"allowed_pairs", pairs},
                        {"meshes", meshes},
                        {"scene", scene_to_json(spec.scene)}};
}

// The model's JSON travels inside the files written from it, and nlohmann::json refuses to write
// a string that is not UTF-8 (it throws type_error 316): such a spec is refused here instead.
Status check_utf8(const UrdfRobotSpec& spec) {
  try {
    (void)spec_json(spec).dump();
  } catch (const nlohmann::json::type_error&) {
    return Status::invalid_argument("the URDF text, a link or joint name, or a mesh name is not valid UTF-8");
  }
  return Status::ok();
}

}  // namespace

Result<std::unique_ptr<RobotModel>> UrdfRobot::make(const UrdfRobotSpec& spec) {
  CSPZ_RETURN_IF_ERROR(check_utf8(spec));
  CSPZ_ASSIGN_OR_RETURN(UrdfChain chain, build_urdf_chain(spec.urdf_text, spec.base_link, spec.tip_link, spec.meshes));
  std::unique_ptr<UrdfRobot> robot(new UrdfRobot(spec, std::move(chain)));
  const auto& joints = robot->chain_.joints;
  if (spec.torque_joint.empty()) {
    robot->torque_joint_ = first_loaded_joint(robot->chain_);
  } else {
    int found = -1;
    for (size_t j = 0; j < joints.size(); ++j) {
      if (joints[j].name == spec.torque_joint) found = static_cast<int>(j);
    }
    if (found < 0) {
      return Status::not_found("torque joint '" + spec.torque_joint + "' is not a movable joint of the chain from '" +
                               spec.base_link + "' to '" + spec.tip_link + "'");
    }
    robot->torque_joint_ = found;
  }
  robot->spec_.torque_joint = joints[static_cast<size_t>(robot->torque_joint_)].name;
  CSPZ_ASSIGN_OR_RETURN(robot->plan_, plan_urdf_collisions(robot->chain_, spec));
  return std::unique_ptr<RobotModel>(std::move(robot));
}

std::vector<Axis> UrdfRobot::default_axes(int64_t samples) const {
  std::vector<Axis> axes;
  for (const MovableJoint& j : chain_.joints) axes.push_back({j.min_deg, j.max_deg, samples});
  return axes;
}

std::unique_ptr<ConfigEvaluator> UrdfRobot::make_evaluator(FieldKind kind) const {
  return std::make_unique<UrdfEvaluator>(chain_, plan_, torque_joint_, kind);
}

std::string UrdfRobot::to_json() const { return spec_json(spec_).dump(); }

Result<std::unique_ptr<RobotModel>> urdf_robot_from_json(const nlohmann::json& j) {
  JsonFields f = JsonFields::document(j, "urdf model");
  UrdfRobotSpec spec;
  f.ignore("model");
  f.optional_string("urdf", &spec.urdf_text);
  f.optional_string("base", &spec.base_link);
  f.optional_string("tip", &spec.tip_link);
  f.optional_string("torque_joint", &spec.torque_joint);
  if (const nlohmann::json* pairs = f.optional_array("allowed_pairs")) {
    for (const auto& p : *pairs) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string()) {
        return Status::invalid_argument("urdf model: each allowed pair must be [link, link]");
      }
      spec.allowed_pairs.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
    }
  }
  if (const nlohmann::json* meshes = f.optional_object("meshes")) {
    for (const auto& [name, m] : meshes->items()) {
      JsonFields mf = JsonFields::document(m, "urdf model: mesh '" + name + "'");
      CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* vertices, mf.array("vertices"));
      CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* triangles, mf.array("triangles"));
      CSPZ_RETURN_IF_ERROR(mf.finish());
      TriangleMesh mesh;
      for (const auto& v : *vertices) {
        if (!v.is_number())
          return Status::invalid_argument("urdf model: mesh '" + name + "': a vertex is not a number");
        mesh.vertices.push_back(v.get<double>());
      }
      for (const auto& t : *triangles) {
        if (!t.is_number_unsigned() || t.get<uint64_t>() > UINT32_MAX)
          return Status::invalid_argument("urdf model: mesh '" + name + "': a vertex index is not a uint32");
        mesh.triangles.push_back(t.get<uint32_t>());
      }
      spec.meshes[name] = std::move(mesh);
    }
  }
  if (const nlohmann::json* sc = f.optional_member("scene")) {
    CSPZ_ASSIGN_OR_RETURN(spec.scene, scene_from_json(*sc));
  }
  CSPZ_RETURN_IF_ERROR(f.finish());
  return make_urdf_robot(spec);
}

}  // namespace detail

Result<std::unique_ptr<RobotModel>> make_urdf_robot(const UrdfRobotSpec& spec) {
  install_robot_models();
  return detail::UrdfRobot::make(spec);
}

}  // namespace cspz
