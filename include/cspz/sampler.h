// The sampler: evaluates a robot model at every voxel of a grid, block by block on a pool of
// threads, and hands the finished blocks to a consumer in ascending block order. At most a
// bounded number of blocks are in flight, so a space far larger than memory streams through
// (the 7-joint inchworm's 894 million voxels into an HDF5 file or a compressor): at most
// 2 * threads + 2 blocks are held at any time. The output
// is the same whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "cspz/compressor.h"
#include "cspz/container.h"
#include "cspz/field.h"
#include "cspz/grid.h"
#include "cspz/map_file.h"
#include "cspz/robot.h"
#include "cspz/status.h"

namespace cspz {

class BlockConsumer {
 public:
  virtual ~BlockConsumer() = default;
  // Receives block `block` of the tiling, whose voxels are `box`: field and mask in C order over
  // the box. Called from the thread that called sample_space, once per block, in ascending
  // block order. A non-ok Status stops the sampling and is returned by sample_space.
  virtual Status consume(int64_t block, const IndexBox& box, std::span<const float> field,
                         std::span<const uint8_t> forbidden) = 0;
};

struct SampleOptions {
  FieldKind field = FieldKind::kTau1;
  int threads = 0;  // worker threads; 0 = one per core
  // Called on the calling thread after each consumed block with voxels done and in total.
  std::function<void(int64_t done, int64_t total)> progress;
};

// REQUIRES (checked, an error otherwise): grid.rank() == model.dof(); the tiling tiles this
// grid's shape.
Status sample_space(const RobotModel& model, const Grid& grid, const BlockTiling& tiling, const SampleOptions& options,
                    BlockConsumer& consumer);

// The whole space in memory (for grids that fit), sampled through sample_space.
Result<SampledSpace> sample_in_memory(const RobotModel& model, const Grid& grid, const SampleOptions& options);

// A tiling suited to sampling and streaming: slabs that span the last axes whole, about
// `target_voxels` voxels each (contiguous runs of the C-order array, long runs of the last
// joints for the models to reuse work along).
BlockTiling sampling_tiling(const Grid& grid, int64_t target_voxels = int64_t{1} << 18);

// The largest grid write_sampled_map samples into memory for the tt and auto codecs (2^28
// voxels: 1.25 GiB of field and mask).
inline constexpr int64_t kInMemorySamplingVoxels = int64_t{1} << 28;

// Samples `model` on `grid` (sampling.field, sampling.threads, sampling.progress), stores an
// analytic mask of block edges `mask_block_edge` (as MaskOptions::block_edge; empty: the
// default), and commits. With field.codec kDct the blocks stream into the DCT compressor
// (field.threads workers) and the space never sits in memory; with kTt or kAuto a grid of at
// most kInMemorySamplingVoxels is sampled into memory and compressed whole, and a larger one is
// kAuto's DCT stream or, for kTt, invalid_argument.
// REQUIRES: validate_options(grid, field) is ok; for the stream, field.rate is not kTargetBytes.
Result<MapSummary> write_sampled_map(const RobotModel& model, const Grid& grid, const SampleOptions& sampling,
                                     const CompressOptions& field, ContainerWriter& writer,
                                     const std::vector<int64_t>& mask_block_edge = {});

}  // namespace cspz
