// Fuzz target: a scene's JSON (doc/scene.md), as a scene file or a robot model carries it. A
// scene that parses must survive its own round trip unchanged.
#include <string_view>

#include "cspz/scene.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto scene = cspz::Scene::from_json(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!scene) return 0;
  const std::string text = scene->to_json();
  const auto again = cspz::Scene::from_json(text);
  CSPZ_FUZZ_CHECK(again && again->to_json() == text);
  return 0;
}
