// zfp (libzfp, fixed-accuracy mode) on a sampled space, held to the same error bound as cspz:
// the largest tolerance found (doubling from the bound, or lowering by 0.8 when the bound itself
// fails) whose maximum error over the free voxels, divided by max |field| over the free voxels,
// meets the bound. zfp compresses at most 4 axes, so a space of more axes
// is folded: its leading axes are merged into one (C order is kept, so no copy is needed).
#pragma once

#include <cstdint>

#include "cspz/field.h"
#include "cspz/status.h"

namespace cspz::peers {

struct ZfpResult {
  int64_t bytes = 0;              // the compressed stream
  double tolerance = 0.0;         // zfp's absolute tolerance: the largest tried that met the bound
  double max_error = 0.0;         // measured: max |decoded - field| over free voxels / max |field| over free voxels
  int tries = 0;                  // zfp runs made by the search
  double compress_seconds = 0.0;  // the run at `tolerance`
  // The run at `tolerance`: the fastest of its `decompress_runs` decompressions, each into an
  // output buffer that was already written.
  double decompress_seconds = 0.0;
};

// REQUIRES: space.validate() is ok. kInvalidArgument for max_error <= 0 or decompress_runs < 1;
// kInternal when zfp fails, or no tolerance in 40 tries meets the bound. Every try decompresses
// `decompress_runs` times (benchmarks that compare decoding speed take the best of several).
Result<ZfpResult> zfp_to_max_error(const SampledSpace& space, double max_error, int decompress_runs = 1);

}  // namespace cspz::peers
