#include <string>

#include "cspz/robot.h"

namespace cspz {

const char* field_kind_name(FieldKind kind) {
  switch (kind) {
    case FieldKind::kTau1:
      return "tau1";
    case FieldKind::kMaxTorque:
      return "max-torque";
    case FieldKind::kEffort:
      return "effort";
  }
  return "?";
}

Result<FieldKind> parse_field_kind(std::string_view name) {
  for (FieldKind k : {FieldKind::kTau1, FieldKind::kMaxTorque, FieldKind::kEffort}) {
    if (name == field_kind_name(k)) return k;
  }
  return Status::invalid_argument("unknown field \"" + std::string(name) + "\" (expected tau1, max-torque or effort)");
}

FieldInfo field_info_for(FieldKind kind) {
  // Every field is computed at every configuration, forbidden or not.
  return {field_kind_name(kind), kind == FieldKind::kEffort ? "N^2 m^2" : "N m", /*defined_at_forbidden=*/true};
}

}  // namespace cspz
