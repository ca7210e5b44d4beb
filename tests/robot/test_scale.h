// How many random cases a test runs: fewer under CSPZ_TEST_SCALE=small (the sanitizer build),
// more under CSPZ_TEST_SCALE=large (runs made once, by hand, whose figures a document cites).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace cspz::test {

// Whether CSPZ_TEST_SCALE=small (the sanitizer build).
inline bool small_scale() {
  const char* s = std::getenv("CSPZ_TEST_SCALE");
  return s && std::strcmp(s, "small") == 0;
}

inline int scaled(int full, int small) { return small_scale() ? small : full; }

inline bool large_scale() {
  const char* s = std::getenv("CSPZ_TEST_SCALE");
  return s && std::strcmp(s, "large") == 0;
}
inline int64_t scaled(int64_t large, int64_t full, int64_t small) {
  return large_scale() ? large : small_scale() ? small : full;
}

}  // namespace cspz::test
