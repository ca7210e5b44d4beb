// Fuzz target: a robot model's JSON (robot_from_json: the built-in inchworm, or a URDF chain
// whose URDF text travels inside), as a file's metadata carries it. A model that parses must
// survive its own round trip unchanged and evaluate one configuration.
#include <string_view>

#include "cspz/robot.h"
#include "robot_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto model = cspz::robot_from_json(std::string_view(reinterpret_cast<const char*>(data), size));
  if (model) cspz::fuzz::check_model(**model);
  return 0;
}
