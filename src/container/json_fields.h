// Reading typed fields out of a parsed JSON object without exceptions, with errors that name the
// field. One reader, two wordings, chosen by who wrote the JSON:
//  - JsonFields::metadata(object, "sections.mask"): a cspz file's metadata or an .npy sidecar.
//    Errors are kCorruption and name the key's path: "metadata has no key sections.mask.codec",
//    "metadata key sections.mask.codec is not a string".
//  - JsonFields::document(object, "scene"): a document a person wrote (a scene, a robot model).
//    Errors are kInvalidArgument and name the document: "scene: missing \"x\"",
//    "scene: \"x\" must be a string"; its numbers must be finite, and finish() reports any key
//    nobody read ("scene: unknown key \"truss\""), so a typo is an error, not silence.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

class JsonFields {
 public:
  // The reader keeps a reference: REQUIRES object outlives it (a temporary is refused below).
  // REQUIRES: object.is_object(). `path` is where object sits in the metadata ("" at the top).
  static JsonFields metadata(const nlohmann::json& object, std::string path);
  // `what` names the document in messages; a non-object is an error kept for finish().
  static JsonFields document(const nlohmann::json& object, std::string what);
  static JsonFields metadata(nlohmann::json&& object, std::string path) = delete;
  static JsonFields document(nlohmann::json&& object, std::string what) = delete;

  // Required fields. Each returns the value, or the first error this reader has met (the one
  // finish() reports).
  Result<const nlohmann::json*> member(const char* key);
  Result<const nlohmann::json*> object(const char* key);
  Result<const nlohmann::json*> array(const char* key);
  Result<std::string> string(const char* key);
  Result<double> number(const char* key);
  Result<int64_t> int64(const char* key);
  // An array of at most `max_size` integers.
  Result<std::vector<int64_t>> int64_array(const char* key, size_t max_size);
  // [{"min_deg", "max_deg", "samples"}, ...] of 1..kMaxRank axes, as axes_to_json writes them;
  // the grid is not yet checked (Grid::make does that).
  Result<std::vector<Axis>> axes(const char* key);

  // Optional fields: each reads the key when present (leaving *out untouched when absent) and
  // keeps an error when its type is wrong.
  void optional_number(const char* key, double* out);
  // As above, and null sets *out to nullopt.
  void optional_number(const char* key, std::optional<double>* out);
  void optional_bool(const char* key, bool* out);
  void optional_int(const char* key, int* out);
  void optional_string(const char* key, std::string* out);
  // The member when present (nullptr when absent, or when it holds another kind, after keeping
  // the error); optional_member takes any kind.
  const nlohmann::json* optional_member(const char* key);
  const nlohmann::json* optional_object(const char* key);
  const nlohmann::json* optional_array(const char* key);
  // Marks a key as read by the caller.
  void ignore(const char* key);

  // The first error met; else, for a document, the first key nobody read.
  Status finish() const;

 private:
  enum class Source { kMetadata, kDocument };
  // What a field must hold. kNumber: a number (finite, in a document); kInt: an integer in int's range.
  enum class Kind { kObject, kArray, kString, kNumber, kBool, kInt64, kInt };
  JsonFields(const nlohmann::json& object, Source source, std::string label);

  // The member `key`, marked as read; nullptr when absent (after keeping the "missing" error
  // when `required`).
  const nlohmann::json* find(const char* key, bool required);
  // The member `key` when present and holding `kind`; else nullptr, after keeping the error (a
  // wrong kind always, absence when `required`).
  const nlohmann::json* typed(const char* key, Kind kind, bool required);
  bool holds(const nlohmann::json& v, Kind kind) const;
  const char* noun(Kind kind) const;
  // `key` as messages name it: its metadata path, or quoted for a document.
  std::string name(const std::string& key) const;
  // Keeps `error` unless an error is kept already (the first wins); returns the kept error.
  Status keep(Status error);
  // Keeps "<key> <problem>" worded for the source.
  Status fail(const std::string& key, const std::string& problem);
  // Keeps "<key> is not <noun>" (metadata) or "<key> must be <noun>" (document).
  Status wrong_type(const std::string& key, const std::string& noun);

  const nlohmann::json& object_;
  Source source_;
  std::string label_;  // the metadata path, or the document's name
  std::set<std::string> read_;
  Status status_;
};

// The axes as [{"min_deg", "max_deg", "samples"}, ...], as the metadata, `cspz info --json` and
// the .npy sidecar write them.
nlohmann::json axes_to_json(const Grid& grid);

}  // namespace cspz::detail
