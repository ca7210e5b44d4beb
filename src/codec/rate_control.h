// From the user's rate control to one block's target (doc/codec.md, "Encoding, step by step", step 7).
#pragma once

#include <cstdint>

#include "codec/block_encoder.h"
#include "codec/quantizer.h"
#include "cspz/compressor.h"

namespace cspz::detail {

// `normalisation` is max |field| over free voxels (or the streaming lower bound of it);
// `fixed_step` is the step of kTargetBytes' current trial.
BlockTarget block_target(const CompressOptions& options, double normalisation, int64_t block_voxels, double fixed_step);

QuantizerShape quantizer_shape(const CompressOptions& options);

}  // namespace cspz::detail
