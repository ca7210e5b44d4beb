// How many random cases a test runs: fewer under CSPZ_TEST_SCALE=small (the sanitizer build).
#pragma once

#include <cstdlib>
#include <cstring>

namespace cspz::test {

inline int scaled(int full, int small) {
  const char* s = std::getenv("CSPZ_TEST_SCALE");
  return s && std::strcmp(s, "small") == 0 ? small : full;
}

}  // namespace cspz::test
