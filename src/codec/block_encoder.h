// Encodes one block to its payload under an error bound: mean of the free voxels subtracted,
// forward DCT, then the largest quantiser step whose decoded block meets the bound on every
// free voxel, found by bracketing and bisection; the payload is decoded again and checked
// before it is returned. A block that no step can satisfy, or whose coded payload would be
// larger than its raw floats, is stored raw (kRaw).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/block_payload.h"
#include "codec/block_reconstruct.h"
#include "codec/quantizer.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

enum class BlockBound : uint8_t {
  kMaxAbsError,  // value = the largest |decoded - original| allowed on a free voxel
  kMeanSquare,   // value = the largest mean of (decoded - original)^2 over free voxels
  kFixedStep,    // value = the quantiser step itself; no bound is checked
};

struct BlockTarget {
  BlockBound bound = BlockBound::kMaxAbsError;
  double value = 0.0;
  double dead_zone = 0.5;  // |c| / Q(k) below this rounds to 0; 0.5 is plain rounding
};

// What the decoded block looks like against the original, on free voxels.
struct BlockErrorStats {
  int64_t free_voxels = 0;
  double max_abs_error = 0.0;
  double sum_sq_error = 0.0;
  double max_abs_value = 0.0;  // max |original| over free voxels
};

class BlockEncoder {
 public:
  // Encodes a block of true shape `shape` whose forbidden voxels are already filled. Appends
  // nothing for a block without a free voxel. On success *bytes holds the payload and *stats
  // the decoded block's errors (from decoding the payload itself).
  // REQUIRES: values and forbidden have the block's voxel count; free values are finite;
  // target.value > 0.
  Status encode(const QuantizerShape& qs, int rank, const Coord& shape, std::span<const float> values,
                std::span<const uint8_t> forbidden, const BlockTarget& target, std::vector<uint8_t>* bytes,
                BlockErrorStats* stats);

 private:
  // Quantises at `step` into trial_ and measures the decoded block; false when q overflows.
  bool try_step(double step, double dead_zone);
  bool meets(const BlockTarget& target) const;
  void measure(const QuantizedBlock& block, BlockErrorStats* stats);

  QuantizerShape qs_;
  int rank_ = 0;
  Coord shape_{};
  std::span<const float> values_;
  std::span<const uint8_t> forbidden_;
  std::vector<double> coefs_;
  std::vector<double> pass_;
  std::vector<int32_t> q_full_;
  std::vector<float> decoded_;
  ReconstructScratch reconstruct_;
  QuantizedBlock trial_;
  QuantizedBlock best_;
  BlockErrorStats trial_stats_;
};

}  // namespace cspz::detail
