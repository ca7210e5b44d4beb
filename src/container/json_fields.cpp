#include "container/json_fields.h"

#include <limits>

namespace cspz::detail {

namespace {
std::string key_path(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

// An integer value that fits in int64.
bool is_int64(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return v.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
  return v.is_number_integer();
}
}  // namespace

Result<const nlohmann::json*> json_member(const nlohmann::json& object, const std::string& path, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) return Status::corruption("metadata has no key " + key_path(path, key));
  return &*it;
}

Result<const nlohmann::json*> json_object_member(const nlohmann::json& object, const std::string& path,
                                                 const char* key) {
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* v, json_member(object, path, key));
  if (!v->is_object()) return Status::corruption("metadata key " + key_path(path, key) + " is not an object");
  return v;
}

Result<std::string> json_string(const nlohmann::json& object, const std::string& path, const char* key) {
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* v, json_member(object, path, key));
  if (!v->is_string()) return Status::corruption("metadata key " + key_path(path, key) + " is not a string");
  return v->get<std::string>();
}

Result<double> json_number(const nlohmann::json& object, const std::string& path, const char* key) {
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* v, json_member(object, path, key));
  if (!v->is_number()) return Status::corruption("metadata key " + key_path(path, key) + " is not a number");
  return v->get<double>();
}

Result<int64_t> json_int(const nlohmann::json& object, const std::string& path, const char* key) {
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* v, json_member(object, path, key));
  if (!is_int64(*v)) return Status::corruption("metadata key " + key_path(path, key) + " is not a 64-bit integer");
  return v->get<int64_t>();
}

Result<std::vector<int64_t>> json_int_array(const nlohmann::json& object, const std::string& path, const char* key,
                                            size_t max_size) {
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* v, json_member(object, path, key));
  if (!v->is_array() || v->size() > max_size) {
    return Status::corruption("metadata key " + key_path(path, key) + " is not an array of at most " +
                              std::to_string(max_size) + " integers");
  }
  std::vector<int64_t> out;
  for (const auto& e : *v) {
    if (!is_int64(e)) return Status::corruption("metadata key " + key_path(path, key) + " holds a non-integer");
    out.push_back(e.get<int64_t>());
  }
  return out;
}

nlohmann::json axes_to_json(const Grid& grid) {
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : grid.axes()) axes.push_back({{"min_deg", a.min_deg}, {"max_deg", a.max_deg}, {"samples", a.samples}});
  return axes;
}

Result<std::vector<Axis>> json_axes(const nlohmann::json& object, const std::string& path, const char* key) {
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* axes, json_member(object, path, key));
  const std::string where = key_path(path, key);
  if (!axes->is_array() || axes->empty() || axes->size() > static_cast<size_t>(kMaxRank)) {
    return Status::corruption("metadata key " + where + " is not an array of 1.." + std::to_string(kMaxRank) + " axes");
  }
  std::vector<Axis> out;
  for (size_t a = 0; a < axes->size(); ++a) {
    const nlohmann::json& ax = (*axes)[a];
    const std::string p = where + "[" + std::to_string(a) + "]";
    if (!ax.is_object()) return Status::corruption("metadata key " + p + " is not an object");
    Axis axis;
    CSPZ_ASSIGN_OR_RETURN(axis.min_deg, json_number(ax, p, "min_deg"));
    CSPZ_ASSIGN_OR_RETURN(axis.max_deg, json_number(ax, p, "max_deg"));
    CSPZ_ASSIGN_OR_RETURN(axis.samples, json_int(ax, p, "samples"));
    out.push_back(axis);
  }
  return out;
}

}  // namespace cspz::detail
