// The spaces behind the committed golden files, in closed form (every value exact in float32),
// and the containers made from them. tests/golden/make_golden.cpp writes the files; the golden
// test checks that the committed files still read back to these spaces and that this build still
// writes them byte for byte.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cspz/field.h"

namespace cspz::golden {

// The ranks that have golden files: golden/rank<R>.cspz.
inline const std::vector<int> kRanks{3, 6};
// The tool version written into golden files, so that they do not change with releases.
inline constexpr const char* kToolVersion = "golden-1";

// field = 0.25 * sum_a (a + 1) * i_a - 1.5; forbidden when sum_a (a + 2) * i_a is a multiple of 4.
SampledSpace golden_space(int rank);
// The container of golden_space(rank) with the raw codecs (rank 3: field blocks 4, mask
// blocks 3, so the sections are not interleaved; rank 6: blocks 2 for both, interleaved).
std::vector<uint8_t> golden_container(int rank);

// Bad files derived from the rank-3 container, each with the words its rejection must name:
// the reject tests of doc/format.md as committed files.
struct BadFile {
  std::string name;
  std::string words;
  std::vector<uint8_t> bytes;
};
std::vector<BadFile> bad_files();

}  // namespace cspz::golden
