// The forbidden-mask codec: how a section of a cspz file stores which voxels are forbidden.
//
// A mask section has its own block tiling (its edge chosen for access speed, independent of the
// field's). The encoder turns a SampledSpace's mask into one byte string per block plus a JSON
// metadata object for the section; a decoder built from that metadata (and the tiling) decodes
// any one block from that block's bytes alone; readers reach it through the
// codec registry (cspz/codec.h). Schemes (doc/mask.md):
//   lossless      exact; per block all-free / all-forbidden / mixed, mixed blocks coded with an
//                 adaptive binary range coder, each voxel predicted by mixing three models of
//                 its n-D context (chosen per section) and refining the mix;
//   conservative  may call a free voxel forbidden, never a forbidden voxel free; a byte budget
//                 or a tolerance on the fraction of free space lost;
//   hull          the paper's scheme: a few convex hulls of sampled forbidden voxels (qhull),
//                 refined by a genetic algorithm; errs both ways; the metadata holds the hulls;
//   analytic      no mask bytes: the reader reruns the robot model's collision check (through
//                 the ForbiddenOracle of cspz/forbidden_oracle.h, which cspz_robotics provides).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cspz/codec.h"
#include "cspz/field.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz {

enum class MaskScheme { kLossless, kConservative, kHull, kAnalytic };

std::string_view mask_scheme_name(MaskScheme scheme);
// "lossless", "conservative", "hull" or "analytic"; anything else is an invalid argument.
Result<MaskScheme> mask_scheme_from_name(std::string_view name);

struct MaskHullOptions {
  int samples = 500;     // forbidden voxels drawn at random
  int population = 5;    // genetic algorithm population
  int generations = 10;  // genetic algorithm generations
  int max_hulls = 8;     // the forbidden region is covered by up to this many convex hulls
  uint64_t seed = 1;     // the same seed gives the same hulls
};

struct MaskOptions {
  MaskScheme scheme = MaskScheme::kLossless;
  // One edge per axis, or one for all; empty: default_mask_block_edge(grid), and for the
  // analytic scheme the lossless scheme's default tile edge (a region read evaluates whole
  // blocks; a query evaluates none). Lossless: rounded up to whole tiles.
  std::vector<int64_t> block_edge;
  // lossless: the edge of the tiles a block holds, each decoded alone by a reader (one edge per
  // axis, or one for all, at least 2 on axes of 2 samples or more); empty: the largest even edge
  // whose cube holds at most 16384 voxels (4 at ranks 6 and 7, 6 at rank 5), at most the axis.
  // Under the tiles lie cells (doc/mask.md, "Tiles over cells"): a voxel of a uniform cell is
  // answered without decoding its tile.
  std::vector<int64_t> tile_edge;
  // conservative: the largest total of block bytes (0: no budget, use max_free_loss).
  int64_t budget_bytes = 0;
  // conservative: the largest fraction of free voxels that may be called forbidden.
  double max_free_loss = 0.0;
  MaskHullOptions hull;
  // Threads that code a lossless mask's chunks, and that decode every block again for
  // encode_mask's check (every scheme but hull); 0: one per core. The bytes do not depend on it.
  int threads = 0;
};

// Blocks of at most 12 * 2^20 voxels (12,582,912): starting from the whole grid, axes 0, 1, ...
// in turn are cut into twice as many near-equal blocks until a block is that small, so the last
// axes stay whole longest (19^6 gives edges 10, 10, 10, 19, 19, 19). Large blocks code smaller
// (in 6-D a 10^6-voxel block has a template neighbour outside it for half its voxels) but cost
// a region read more: a read decodes every block it touches.
std::vector<int64_t> default_mask_block_edge(const Grid& grid);

// How a decoded mask differs from the true one (all counts are voxels).
struct MaskErrors {
  int64_t free_voxels = 0;       // free in the true mask
  int64_t forbidden_voxels = 0;  // forbidden in the true mask
  int64_t false_free = 0;        // forbidden but decoded free: must be 0 except for "hull"
  int64_t false_forbidden = 0;   // free but decoded forbidden: the free space lost
  // Voxels compared: the whole grid, except for "hull" on grids over 2^21 voxels, whose
  // errors are measured on 200,000 random voxels (the counts above are then over that sample);
  // 0 when the errors were not measured (encode_analytic_mask).
  int64_t measured_voxels = 0;
  double false_free_fraction() const;       // of forbidden voxels
  double false_forbidden_fraction() const;  // of free voxels ("fraction of free space lost")
};

struct EncodedMask {
  MaskScheme scheme = MaskScheme::kLossless;
  BlockTiling tiling;
  std::string metadata;                      // the section's metadata, compact JSON; names "scheme"
  std::vector<std::vector<uint8_t>> blocks;  // one per block of `tiling`; none for "analytic"
  MaskErrors errors;                         // measured by the encoder against the input

  int64_t block_bytes() const;
  // block_bytes() plus the metadata's compact JSON text: what the mask costs in the file.
  int64_t total_bytes() const;
};

// Encodes `space.forbidden` (analytic needs `space.robot_json`). Bad options are an
// invalid-argument error.
Result<EncodedMask> encode_mask(const SampledSpace& space, const MaskOptions& options);

// The analytic scheme for a space known only as a stream of blocks: it needs the grid, the
// robot (whose collision checks readers rerun) and the block edges (as MaskOptions::block_edge;
// empty: the default), never the mask. Its errors are zero by construction and not measured
// (errors.measured_voxels is 0).
Result<EncodedMask> encode_analytic_mask(const Grid& grid, std::string_view robot_json,
                                         const std::vector<int64_t>& block_edge = {});

// The container codec name of a scheme's mask section: "mask-lossless", "mask-conservative",
// "mask-hull", "mask-analytic". A writer stores EncodedMask::metadata as the section's params
// and the blocks in order (none for analytic); the registry maps the name back to a decoder.
std::string_view mask_codec_name(MaskScheme scheme);

}  // namespace cspz
