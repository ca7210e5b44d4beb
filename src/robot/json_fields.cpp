#include "robot/json_fields.h"

#include <cmath>

namespace cspz::detail {

JsonFields::JsonFields(const nlohmann::json& j, std::string what) : j_(j), what_(std::move(what)) {
  if (!j_.is_object()) fail("must be a JSON object");
}

void JsonFields::fail(const std::string& message) {
  if (status_.is_ok()) status_ = Status::invalid_argument(what_ + ": " + message);
}

void JsonFields::optional_number(const char* key, double* out) {
  read_.insert(key);
  if (!j_.is_object() || !j_.contains(key)) return;
  const auto& v = j_.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) return fail(std::string("\"") + key + "\" must be a finite number");
  *out = v.get<double>();
}

void JsonFields::optional_int(const char* key, int* out) {
  read_.insert(key);
  if (!j_.is_object() || !j_.contains(key)) return;
  const auto& v = j_.at(key);
  if (!v.is_number_integer()) return fail(std::string("\"") + key + "\" must be an integer");
  *out = v.get<int>();
}

void JsonFields::optional_string(const char* key, std::string* out) {
  read_.insert(key);
  if (!j_.is_object() || !j_.contains(key)) return;
  const auto& v = j_.at(key);
  if (!v.is_string()) return fail(std::string("\"") + key + "\" must be a string");
  *out = v.get<std::string>();
}

void JsonFields::ignore(const char* key) { read_.insert(key); }

const nlohmann::json* JsonFields::required(const char* key) {
  read_.insert(key);
  if (!j_.is_object() || !j_.contains(key)) {
    fail(std::string("missing \"") + key + "\"");
    return nullptr;
  }
  return &j_.at(key);
}

Status JsonFields::finish() const {
  if (!status_.is_ok() || !j_.is_object()) return status_;
  for (const auto& [key, value] : j_.items()) {
    if (!read_.count(key)) return Status::invalid_argument(what_ + ": unknown key \"" + key + "\"");
  }
  return Status::ok();
}

}  // namespace cspz::detail
