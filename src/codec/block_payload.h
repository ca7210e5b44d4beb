// The bytes of one field block (doc/codec.md, "The bitstream of one block"), and the quantised
// block they describe.
//
//   size 0           the block has no free voxel; it decodes to 0 everywhere
//   u8 kind = 1      kMeanOnly:     f32 mean                       every voxel decodes to mean
//   u8 kind = 2      kCoefficients: f32 mean, f32 step, rank x varint K_a (1 <= K_a <= edge),
//                                   then the range-coded coefficients of the box (coefficient_coder.h)
//   u8 kind = 3      kRaw:          f32 value of every voxel, C order (when no step meets the bound)
// Floats are IEEE-754 binary32 little-endian; varints are LEB128 (7 bits a byte, low first).
#pragma once

#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include "codec/coefficient_tree.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

enum class BlockKind : uint8_t { kEmpty = 0, kMeanOnly = 1, kCoefficients = 2, kRaw = 3 };

struct QuantizedBlock {
  QuantizedBlock() = default;
  // A block whose storage comes from `memory` (a decoder's scratch arena), its tree reserving
  // its full box when asked (CoefficientTree).
  QuantizedBlock(std::pmr::memory_resource* memory, bool reserve_full_box) : q(memory, reserve_full_box), raw(memory) {}

  BlockKind kind = BlockKind::kEmpty;
  float mean = 0.0f;
  float step = 0.0f;
  Coord box{};                  // kCoefficients: the box of coded coefficients
  CoefficientTree q;            // kCoefficients: the nonzero coefficients of the box
  std::pmr::vector<float> raw;  // kRaw: the block's voxels, C order
};

// Appends the payload of `block` (a block of `rank` axes) to *out.
void write_block_payload(int rank, const QuantizedBlock& block, std::vector<uint8_t>* out);

// Parses a payload of a block of true shape `shape`. Reuses block->q and block->raw's storage;
// memory grows with the nonzero coefficients, not with the box. `models`: memory for the
// coefficient decoder's models (decode_coefficients), or empty to allocate them for the call.
// A corruption error names what is wrong (unknown kind, box larger than the block, short data).
Status read_block_payload(int rank, const Coord& shape, std::span<const uint8_t> bytes, QuantizedBlock* block,
                          std::span<uint8_t> models = {});

}  // namespace cspz::detail
