// Fuzz target: a robot model's JSON (robot_from_json: the built-in inchworm, or a URDF chain
// whose URDF text travels inside), as a file's metadata carries it. A model that parses must
// survive its own round trip unchanged and evaluate one configuration.
#include <string_view>
#include <vector>

#include "cspz/robot.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto model = cspz::robot_from_json(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!model) return 0;
  const std::string text = (*model)->to_json();
  const auto again = cspz::robot_from_json(text);
  CSPZ_FUZZ_CHECK(again && (*again)->to_json() == text);
  std::vector<double> q;
  for (const cspz::Axis& a : (*model)->default_axes(3)) q.push_back(a.angle_deg(1));
  (void)(*model)->is_forbidden(q);
  return 0;
}
