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

// The space behind the codec golden files: 4 axes of 8, 7, 6 and 9 samples, a smooth field
// (sines, defined at forbidden voxels too) and a ball of forbidden voxels.
SampledSpace coded_space();

// One file per codec version that this build writes, and for lossless mask versions 3 and 4,
// which it still reads; golden/codecs/<name>.cspz. `name` is <field codec><version>-<mask
// codec><version>. `mask_exact`: the mask decodes to coded_space()'s (lossless, analytic);
// `conservative`: it calls no forbidden voxel free. `written`: this build writes it (false: an
// older version it only reads, whose committed file stays as it was). An empty `bytes` of a
// written file: this build cannot write it (the hull scheme without qhull).
struct CodedGolden {
  std::string name;
  std::string field_codec;
  int field_version;
  std::string mask_codec;
  int mask_version;
  bool mask_exact;
  bool conservative;
  double bound;  // the field's bound on free voxels: max |error|, or the RMSE when rmse
  bool rmse;
  SampledSpace space;  // what it was made from
  std::vector<uint8_t> bytes;
  bool written = true;
};
std::vector<CodedGolden> coded_goldens();
// The checksums of a space's decoded field (float32 little-endian) and mask (one byte a voxel),
// XXH64 as 16 hex digits: golden/codecs/decoded.json holds them for every codec golden file.
std::string field_checksum(const SampledSpace& s);
std::string mask_checksum(const SampledSpace& s);

// Bad files derived from the rank-3 container, each with the words its rejection must name:
// the reject tests of doc/format.md as committed files.
struct BadFile {
  std::string name;
  std::string words;
  std::vector<uint8_t> bytes;
};
std::vector<BadFile> bad_files();

}  // namespace cspz::golden
