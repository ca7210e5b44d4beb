// The warning `cspz sample` gives when a space is degenerate: more than 99% of it forbidden (the
// pairs and scene objects that touch in most of the forbidden configurations, found by a
// collision census of random grid samples), or none of it.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "cspz/grid.h"
#include "cspz/robot.h"

namespace cspz::tool {

inline constexpr double kDegenerateForbiddenFraction = 0.99;

// Nothing when the space is not degenerate; otherwise {"kind": "mostly_forbidden" or
// "nothing_forbidden", "forbidden_fraction", "samples" (census configurations), "causes":
// [{"a", "b", "scene", "fraction"}...] (fraction: of the forbidden census configurations),
// "message" (one line)}. Errors of the census are not the user's: the warning then has no causes.
std::optional<nlohmann::json> degenerate_space_warning(const RobotModel& model, const Grid& grid, int64_t forbidden,
                                                       int threads);

}  // namespace cspz::tool
