// A scene's JSON form (doc/scene.md) as a JSON value, for the robot models' documents that embed
// it; cspz/scene.h offers the same as text.
#pragma once

#include <nlohmann/json.hpp>

#include "cspz/scene.h"

namespace cspz::detail {

// Unknown keys, non-finite numbers and empty boxes are invalid arguments.
Result<Scene> scene_from_json(const nlohmann::json& j);
nlohmann::json scene_to_json(const Scene& scene);

}  // namespace cspz::detail
