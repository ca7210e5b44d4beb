// Chooses a section's context template from its own data (greedy forward selection).
//
// The candidates are every causal offset with entries in {-1, 0, 1} (at most 4 non-zero
// entries at rank 8, to bound the search) and two steps back along each axis. Diagonal
// offsets matter: for a serial chain, q + (-1 along joint a, +1 along joint a+1) keeps every
// later link's absolute angle, so such neighbours predict far better than axis neighbours. Starting from the empty
// template, each step adds the candidate that most lowers the conditional entropy H(voxel | context) measured on a
// sample of the mixed blocks' voxels (with the walk's block-local rule: a missing neighbour reads as the first offset
// taken so far whose neighbour is not missing); it stops at mask_template_limit offsets or when the saving, scaled to
// all mixed voxels, no longer pays for the prior bytes the larger context table adds: those offsets are the primary
// context (at most kMaskPrimaryMax). The search then goes on up to mask_template_limit offsets in all (the secondary
// context, which stores no priors) while an offset's saving, scaled to all mixed voxels, exceeds the 2 * rank + 3 bytes
// its text takes in the metadata. The primary length is then settled by coding (MaskContextModel::train).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"
#include "mask/cell_tile_coder.h"
#include "mask/mixed_block_context.h"

namespace cspz::detail {

// One mixed block as the search sees it.
struct MaskBlockSample {
  Coord shape{};
  std::span<const uint8_t> voxels;  // C order over shape, 0 or 1
  // A tile over cells (codec versions 5 and 6): the search and the coding see what its walk sees
  // (cell_tile_walk.h) and only its coded voxels; nullptr for a block.
  const CellTileSample* cells = nullptr;

  // Whether the block's code holds voxel v.
  bool coded(int64_t v) const { return cells == nullptr || cells->coded[static_cast<size_t>(v)] != 0; }
  // The voxels the block's code holds.
  int64_t coded_voxels() const;
};

// The candidate offsets for `rank`, in a fixed order.
std::vector<MaskOffset> mask_offset_candidates(int rank);

// The most offsets a template may take for mixed blocks of at most `block_voxels` voxels:
// bit_width(block_voxels) + 2, at most kMaskTemplateMax. A block visits at most block_voxels of
// the 2^(offsets + 1) secondary contexts and the models restart with every block, so a larger
// table learns little more, while it costs the decoder its memory: 2^21 models (8 MB) at 20
// offsets against 256 kB at the 15 that blocks of 4^6 voxels allow.
int mask_template_limit(int64_t block_voxels);

// `max_offsets`: at most this many offsets (capped by mask_template_limit of the blocks' coded
// voxels). REQUIRES: rank in 1..kMaxRank; every block's shape has that rank.
MaskContextTemplate choose_mask_context_template(int rank, std::span<const MaskBlockSample> blocks,
                                                 int max_offsets = kMaskTemplateMax,
                                                 int64_t max_sampled_voxels = 1 << 20);

}  // namespace cspz::detail
