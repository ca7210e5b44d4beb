// Writes the .cspz file the C test reads: test::irregular_space over the grid below, raw codecs.
// Usage: capi_write_fixture OUT.cspz
#include <cstdio>

#include "test_space.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  // Keep in step with capi_test.c, which recomputes the field and mask from the same formula.
  const cspz::SampledSpace s = cspz::test::irregular_space({{-90, 90, 7}, {-60, 60, 5}, {0, 45, 4}});
  const auto bytes = cspz::test::pack(s, {3, 2, 4}, {2, 5, 3});
  std::FILE* f = std::fopen(argv[1], "wb");
  if (f == nullptr || bytes.empty()) return 1;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok ? 0 : 1;
}
