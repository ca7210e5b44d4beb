#include <string>

#include <nlohmann/json.hpp>
#include "container/json_fields.h"
#include "cspz/robot.h"

#include "robot/inchworm_model.h"
#include "robot/urdf_model.h"

namespace cspz {

Status RobotModel::evaluate(std::span<const double> q_deg, FieldKind kind, double* value, bool* forbidden) const {
  return make_evaluator(kind)->evaluate(q_deg, value, forbidden);
}

Status ConfigEvaluator::contacts(std::span<const double>, std::span<uint8_t>) {
  return Status::unsupported("this robot model does not report which of its parts touch");
}

bool RobotModel::is_forbidden(std::span<const double> q_deg) const {
  double value = 0;
  bool forbidden = true;
  if (!evaluate(q_deg, FieldKind::kTau1, &value, &forbidden).is_ok()) return true;
  return forbidden;
}

Result<std::unique_ptr<RobotModel>> robot_from_json(std::string_view json_text) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::invalid_argument("the robot description is not valid JSON");
  CSPZ_ASSIGN_OR_RETURN(const std::string model, detail::JsonFields::document(j, "robot JSON").string("model"));
  if (model == "inchworm") return detail::inchworm_from_json(j);
  if (model == "urdf") return detail::urdf_robot_from_json(j);
  return Status::invalid_argument("unknown robot model \"" + model + "\" (expected inchworm or urdf)");
}

}  // namespace cspz
