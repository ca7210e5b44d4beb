#include "container/json_fields.h"

#include <cmath>
#include <limits>

namespace cspz::detail {

namespace {
std::string key_path(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// An integer value that fits in int64.
bool is_int64(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return v.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
  return v.is_number_integer();
}

bool is_int(const nlohmann::json& v) {
  if (!is_int64(v)) return false;
  const int64_t i = v.get<int64_t>();
  return i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max();
}
}  // namespace

JsonFields::JsonFields(const nlohmann::json& object, Source source, std::string label)
    : object_(object), source_(source), label_(std::move(label)) {}

JsonFields JsonFields::metadata(const nlohmann::json& object, std::string path) {
  return JsonFields(object, Source::kMetadata, std::move(path));
}

JsonFields JsonFields::document(const nlohmann::json& object, std::string what) {
  JsonFields f(object, Source::kDocument, std::move(what));
  if (!object.is_object()) f.keep(Status::invalid_argument(f.label_ + ": must be a JSON object"));
  return f;
}

Status JsonFields::keep(Status error) {
  if (status_.is_ok()) status_ = std::move(error);
  return status_;
}

std::string JsonFields::name(const std::string& key) const {
  return source_ == Source::kMetadata ? key_path(label_, key) : "\"" + key + "\"";
}

Status JsonFields::fail(const std::string& key, const std::string& problem) {
  if (source_ == Source::kMetadata) return keep(Status::corruption("metadata key " + name(key) + " " + problem));
  return keep(Status::invalid_argument(label_ + ": " + name(key) + " " + problem));
}

Status JsonFields::wrong_type(const std::string& key, const std::string& noun) {
  return fail(key, (source_ == Source::kMetadata ? "is not " : "must be ") + noun);
}

bool JsonFields::holds(const nlohmann::json& v, Kind kind) const {
  switch (kind) {
    case Kind::kObject:
      return v.is_object();
    case Kind::kArray:
      return v.is_array();
    case Kind::kBool:
      return v.is_boolean();
    case Kind::kString:
      return v.is_string();
    case Kind::kNumber:
      return v.is_number() && (source_ == Source::kMetadata || std::isfinite(v.get<double>()));
    case Kind::kInt64:
      return is_int64(v);
    case Kind::kInt:
      return is_int(v);
  }
  return false;
}

const char* JsonFields::noun(Kind kind) const {
  switch (kind) {
    case Kind::kObject:
      return "an object";
    case Kind::kArray:
      return "an array";
    case Kind::kBool:
      return "true or false";
    case Kind::kString:
      return "a string";
    case Kind::kNumber:
      return source_ == Source::kMetadata ? "a number" : "a finite number";
    case Kind::kInt64:
      return "a 64-bit integer";
    case Kind::kInt:
      return "an integer";
  }
  return "";
}

const nlohmann::json* JsonFields::find(const char* key, bool required) {
  read_.insert(key);
  const auto it = object_.find(key);  // end() for a non-object
  if (it != object_.end()) return &*it;
  if (!required) return nullptr;
  if (source_ == Source::kMetadata) {
    keep(Status::corruption("metadata has no key " + name(key)));
  } else {
    keep(Status::invalid_argument(label_ + ": missing " + name(key)));
  }
  return nullptr;
}

const nlohmann::json* JsonFields::typed(const char* key, Kind kind, bool required) {
  const nlohmann::json* v = find(key, required);
  if (v == nullptr) return nullptr;
  if (holds(*v, kind)) return v;
  wrong_type(key, noun(kind));
  return nullptr;
}

Result<const nlohmann::json*> JsonFields::member(const char* key) {
  const nlohmann::json* v = find(key, /*required=*/true);
  if (v == nullptr) return status_;
  return v;
}

Result<const nlohmann::json*> JsonFields::object(const char* key) {
  const nlohmann::json* v = typed(key, Kind::kObject, /*required=*/true);
  if (v == nullptr) return status_;
  return v;
}

Result<const nlohmann::json*> JsonFields::array(const char* key) {
  const nlohmann::json* v = typed(key, Kind::kArray, /*required=*/true);
  if (v == nullptr) return status_;
  return v;
}

Result<std::string> JsonFields::string(const char* key) {
  const nlohmann::json* v = typed(key, Kind::kString, /*required=*/true);
  if (v == nullptr) return status_;
  return v->get<std::string>();
}

Result<double> JsonFields::number(const char* key) {
  const nlohmann::json* v = typed(key, Kind::kNumber, /*required=*/true);
  if (v == nullptr) return status_;
  return v->get<double>();
}

Result<int64_t> JsonFields::int64(const char* key) {
  const nlohmann::json* v = typed(key, Kind::kInt64, /*required=*/true);
  if (v == nullptr) return status_;
  return v->get<int64_t>();
}

Result<std::vector<int64_t>> JsonFields::int64_array(const char* key, size_t max_size) {
  const nlohmann::json* v = find(key, /*required=*/true);
  if (v == nullptr) return status_;
  if (!v->is_array() || v->size() > max_size) {
    return wrong_type(key, "an array of at most " + std::to_string(max_size) + " integers");
  }
  std::vector<int64_t> out;
  for (const auto& e : *v) {
    if (!is_int64(e)) return fail(key, "holds a non-integer");
    out.push_back(e.get<int64_t>());
  }
  return out;
}

Result<std::vector<Axis>> JsonFields::axes(const char* key) {
  const nlohmann::json* v = find(key, /*required=*/true);
  if (v == nullptr) return status_;
  if (!v->is_array() || v->empty() || v->size() > static_cast<size_t>(kMaxRank)) {
    return wrong_type(key, "an array of 1.." + std::to_string(kMaxRank) + " axes");
  }
  std::vector<Axis> out;
  for (size_t a = 0; a < v->size(); ++a) {
    const std::string element = std::string(key) + "[" + std::to_string(a) + "]";
    const nlohmann::json& ax = (*v)[a];
    if (!ax.is_object()) return wrong_type(element, noun(Kind::kObject));
    JsonFields f(ax, source_, source_ == Source::kMetadata ? name(element) : label_ + " " + name(element));
    Axis axis;
    if (const nlohmann::json* x = f.typed("min_deg", Kind::kNumber, /*required=*/true)) axis.min_deg = x->get<double>();
    if (const nlohmann::json* x = f.typed("max_deg", Kind::kNumber, /*required=*/true)) axis.max_deg = x->get<double>();
    if (const nlohmann::json* x = f.typed("samples", Kind::kInt64, /*required=*/true)) axis.samples = x->get<int64_t>();
    if (!f.status_.is_ok()) return keep(f.status_);
    out.push_back(axis);
  }
  return out;
}

void JsonFields::optional_number(const char* key, double* out) {
  if (const nlohmann::json* v = typed(key, Kind::kNumber, /*required=*/false)) *out = v->get<double>();
}

void JsonFields::optional_number(const char* key, std::optional<double>* out) {
  if (const auto it = object_.find(key); it != object_.end() && it->is_null()) {
    read_.insert(key);
    *out = std::nullopt;
    return;
  }
  if (const nlohmann::json* v = typed(key, Kind::kNumber, /*required=*/false)) *out = v->get<double>();
}

void JsonFields::optional_bool(const char* key, bool* out) {
  if (const nlohmann::json* v = typed(key, Kind::kBool, /*required=*/false)) *out = v->get<bool>();
}

const nlohmann::json* JsonFields::optional_member(const char* key) { return find(key, /*required=*/false); }

const nlohmann::json* JsonFields::optional_object(const char* key) {
  return typed(key, Kind::kObject, /*required=*/false);
}

const nlohmann::json* JsonFields::optional_array(const char* key) {
  return typed(key, Kind::kArray, /*required=*/false);
}

void JsonFields::optional_int(const char* key, int* out) {
  if (const nlohmann::json* v = typed(key, Kind::kInt, /*required=*/false)) *out = v->get<int>();
}

void JsonFields::optional_string(const char* key, std::string* out) {
  if (const nlohmann::json* v = typed(key, Kind::kString, /*required=*/false)) *out = v->get<std::string>();
}

void JsonFields::ignore(const char* key) { read_.insert(key); }

Status JsonFields::finish() const {
  if (!status_.is_ok() || source_ == Source::kMetadata || !object_.is_object()) return status_;
  for (const auto& [key, value] : object_.items()) {
    if (!read_.count(key)) return Status::invalid_argument(label_ + ": unknown key " + name(key));
  }
  return Status::ok();
}

nlohmann::json axes_to_json(const Grid& grid) {
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : grid.axes())
    axes.push_back({{"min_deg", a.min_deg}, {"max_deg", a.max_deg}, {"samples", a.samples}});
  return axes;
}

}  // namespace cspz::detail
