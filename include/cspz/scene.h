// The obstacles around a robot: the truss it climbs on (a half-space) and boxes.
//
// A scene lives in the robot's vertical plane: x horizontal, pointing away from the truss, and
// y up (doc/design.md). A URDF robot meets the same scene in its base link's frame with that
// plane mapped to the base's x–z plane (URDF's z is up): scene x = base x, scene y = base z, and
// each box extends kSceneBoxDepth / 2 to either side of the plane along the base's y axis.
// doc/scene.md specifies the JSON form.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cspz/status.h"

namespace cspz {

// Depth (metres, along the base's y axis) of a scene box when a URDF robot meets it.
inline constexpr double kSceneBoxDepth = 2.0;

// An axis-aligned box in the plane. Invariant: x_min < x_max, y_min < y_max.
struct SceneBox {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool operator==(const SceneBox&) const = default;
};

struct Scene {
  // The truss fills x < *truss_x; no truss when empty.
  std::optional<double> truss_x;
  std::vector<SceneBox> boxes;

  // doc/design.md, "The default robot": truss x < 0, one box x in [0, 0.08], y in [0.20, 0.24].
  static Scene default_scene();
  // Reads the JSON form (text); malformed JSON, unknown keys, non-finite numbers and empty
  // boxes are errors.
  static Result<Scene> from_json(std::string_view json_text);
  // The JSON form as compact text.
  std::string to_json() const;
  // In words, for people: "no obstacles", "truss x < 0 m and 1 box", "2 boxes".
  std::string describe() const;

  bool operator==(const Scene&) const = default;
};

// Reads and parses a scene file; the message names the file.
Result<Scene> load_scene_file(const std::string& path);

}  // namespace cspz
