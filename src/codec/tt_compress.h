// Compressing a field with the "tt" codec (doc/tt.md): the whole grid as one block, with the
// rate modes of cspz/compressor.h (all but the DCT's threshold).
#pragma once

#include "codec/tt_field_decoder.h"
#include "cspz/compressor.h"

namespace cspz {

struct TtCompressResult {
  BlockTiling tiling;  // one block: every edge the whole axis
  detail::TtCodecParams params;
  CompressStats stats;  // measured by decoding the payload, over free voxels
  int bond[kMaxRank + 1] = {};
  int64_t parameters = 0;   // core numbers
  int64_t corrections = 0;  // voxels with a sparse correction
};

// Whether the tt codec serves these options: every rate mode but kThreshold, and no block edge
// other than the whole axes. The error names the option that stands in the way.
Status tt_serves(const Grid& grid, const CompressOptions& options);

// Compresses the field of `space` (validated) into one block handed to `sink`; forbidden voxels
// are don't-care (NaN allowed). Rate modes: kMaxError (E x max|field|), kMaxAbsError, kRmse
// (R x max|field|) are guarantees over free voxels; kTargetBytes keeps the smallest max-abs
// bound (bisected in log space to 2%) whose payload fits. Options tt_serves rejects are
// invalid_argument.
Result<TtCompressResult> compress_field_tt(const SampledSpace& space, const CompressOptions& options, BlockSink& sink);

// The result as compress_field reports it: codec "tt", its section parameters and ranks.
CompressResult compress_result_of(const TtCompressResult& tt);

}  // namespace cspz
