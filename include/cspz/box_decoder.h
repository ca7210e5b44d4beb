// Decoding any box of voxels from an open container through the codec registry, so that a tool
// (decompress, the golden tests) works for every codec without knowing it. Keeps the last
// decoded block of each section, so walking the boxes of one tiling decodes each block of the
// other section about once when the two tilings nest. Planners read regions through the
// Reader (cspz/reader.h) instead, with its bounded cache.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "cspz/codec.h"
#include "cspz/container.h"
#include "cspz/field.h"

namespace cspz {

class BoxDecoder {
 public:
  // REQUIRES: reader outlives the decoder.
  static Result<std::unique_ptr<BoxDecoder>> make(const ContainerReader& reader);

  // Writes the voxels of `box` (dense, C order over the box) into field and forbidden.
  // REQUIRES: box lies inside the grid, non-empty; both spans hold box.voxels(rank) entries.
  Status decode_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden);

  BoxDecoder(const ContainerReader& reader, std::unique_ptr<FieldDecoder> field, std::unique_ptr<MaskDecoder> mask);

 private:
  template <typename T, typename Decoder>
  struct SectionState {
    const Decoder* decoder;
    int64_t cached_block = -1;
    std::vector<T> voxels;
  };
  template <typename T, typename Decoder>
  Status decode_section(Section s, SectionState<T, Decoder>& state, const IndexBox& box, std::span<T> out);

  const ContainerReader& reader_;
  std::unique_ptr<FieldDecoder> field_decoder_;
  std::unique_ptr<MaskDecoder> mask_decoder_;
  SectionState<float, FieldDecoder> field_;
  SectionState<uint8_t, MaskDecoder> mask_;
  std::vector<uint8_t> scratch_;
  std::vector<int64_t> blocks_;
};

// The whole space: both sections decoded, with the metadata's names and robot. kUnsupported for
// a grid of more than kMaxWholeDecodeVoxels voxels (cspz/limits.h), before anything is allocated.
Result<SampledSpace> decode_space(const ContainerReader& reader);

}  // namespace cspz
