#include <string>

#include "core/name_table.h"
#include "cspz/robot.h"

namespace cspz {

namespace {

constexpr detail::NameTable<FieldKind, 3> kFieldKindNames{
    {{{FieldKind::kTau1, "tau1"}, {FieldKind::kMaxTorque, "max-torque"}, {FieldKind::kEffort, "effort"}}}};

}  // namespace

const char* field_kind_name(FieldKind kind) { return kFieldKindNames.name(kind); }

Result<FieldKind> parse_field_kind(std::string_view name) { return kFieldKindNames.parse(name, "field"); }

FieldInfo field_info_for(FieldKind kind) {
  // Every field is computed at every configuration, forbidden or not.
  return {field_kind_name(kind), kind == FieldKind::kEffort ? "N^2 m^2" : "N m", /*defined_at_forbidden=*/true};
}

}  // namespace cspz
