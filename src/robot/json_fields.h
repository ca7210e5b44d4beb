// Strict reading of a JSON object's fields: each field read is ticked off, and finish() reports
// the first wrong type or any key nobody read (a typo in a scene file is an error, not silence).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cspz/status.h"

namespace cspz::detail {

class JsonFields {
 public:
  // `what` names the object in messages ("scene", "inchworm model").
  JsonFields(const nlohmann::json& j, std::string what);

  // Each reads the key when present (leaving *out untouched when absent) and records an error
  // when its type is wrong or a number is not finite.
  void optional_number(const char* key, double* out);
  void optional_int(const char* key, int* out);
  void optional_string(const char* key, std::string* out);
  // Marks a key as read by the caller.
  void ignore(const char* key);
  // REQUIRES: the key is present (else an error is recorded and nullptr returned).
  const nlohmann::json* required(const char* key);

  Status finish() const;

 private:
  void fail(const std::string& message);

  const nlohmann::json& j_;
  std::string what_;
  std::set<std::string> read_;
  Status status_;
};

}  // namespace cspz::detail
