// From a parsed block to its voxel values: dequantise, inverse DCT over the coefficient tree
// (tree_inverse.h), add the mean. The
// one path by which both the decoder and the encoder's verification compute decoded values.
#pragma once

#include <memory_resource>
#include <span>
#include <vector>

#include "codec/block_payload.h"
#include "codec/quantizer.h"
#include "codec/tree_inverse.h"

namespace cspz::detail {

// Buffers that grow to the largest block seen, so that decoding allocates only at first use.
struct ReconstructScratch {
  ReconstructScratch() = default;
  // Buffers taken from `memory` (a decoder's scratch arena).
  explicit ReconstructScratch(std::pmr::memory_resource* memory) : line_values(memory), inverse(memory) {}
  // What reconstruct_block takes from a fresh scratch's memory for a block of `shape`, at most.
  static size_t bytes_for(int rank, const Coord& shape);

  std::pmr::vector<float> line_values;
  TreeInverseScratch inverse;
};

// Writes the block's voxels (dense C order over `shape`) into out.
// REQUIRES: out.size() == voxels of shape; block parsed for this shape.
void reconstruct_block(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block,
                       std::span<float> out, ReconstructScratch* scratch);

}  // namespace cspz::detail
