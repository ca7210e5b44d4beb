// How many random cases a test runs: fewer under CSPZ_TEST_SCALE=small (the sanitizer build).
#pragma once

#include <cstdlib>
#include <cstring>

namespace cspz::test {

// Whether CSPZ_TEST_SCALE=small (the sanitizer build).
inline bool small_scale() {
  const char* s = std::getenv("CSPZ_TEST_SCALE");
  return s && std::strcmp(s, "small") == 0;
}

inline int scaled(int full, int small) { return small_scale() ? small : full; }

}  // namespace cspz::test
