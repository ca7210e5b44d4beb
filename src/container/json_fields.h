// Reading typed values out of parsed JSON without exceptions: each getter names the key's path
// ("sections.mask.block_edge") in its error. Used for the container's metadata and codec params.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// The member `key` of `object` (found at `path`), or kCorruption naming path.key.
// REQUIRES: object.is_object().
Result<const nlohmann::json*> json_member(const nlohmann::json& object, const std::string& path, const char* key);
Result<const nlohmann::json*> json_object_member(const nlohmann::json& object, const std::string& path, const char* key);
Result<std::string> json_string(const nlohmann::json& object, const std::string& path, const char* key);
Result<double> json_number(const nlohmann::json& object, const std::string& path, const char* key);
Result<int64_t> json_int(const nlohmann::json& object, const std::string& path, const char* key);
// An array of at most `max_size` integers.
Result<std::vector<int64_t>> json_int_array(const nlohmann::json& object, const std::string& path, const char* key,
                                            size_t max_size);

// The axes as [{"min_deg", "max_deg", "samples"}, ...], as the metadata, `cspz info --json` and
// the .npy sidecar write them.
nlohmann::json axes_to_json(const Grid& grid);
// Parses such an array (the member `key` of `object`) of 1..kMaxRank axes; the grid is not yet
// checked (Grid::make does that).
Result<std::vector<Axis>> json_axes(const nlohmann::json& object, const std::string& path, const char* key);

}  // namespace cspz::detail
