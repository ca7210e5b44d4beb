// A space compressed into a .cspz file held in memory (DCT field section, lossless or analytic
// mask section; written by map_file.h as `cspz compress` writes), and the file read back through the
// region reader, as a planner would read it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cspz/compressor.h"
#include "cspz/field.h"
#include "cspz/mask.h"
#include "cspz/reader.h"
#include "cspz/robot.h"
#include "cspz/status.h"

namespace cspz::experiments {

// How the experiments lay out the field. Either way the field is coded as sampled (--fill keep):
// the inchworm's torque is defined at forbidden configurations too, and smoother there than any
// fill (BENCHMARKS.md, "Fill choice").
enum class FieldLayout {
  kWholeAxes,  // the whole grid as one block, tt or DCT (FieldCodec::kAuto, the smaller): the
               // tables and slices
  kBlocks8,    // blocks of edge 8: planning through the reader, and spaces streamed in bounded memory
};

struct CompressedMap {
  std::vector<uint8_t> file;  // the whole .cspz file
  int64_t field_bytes = 0;    // the field section's blocks
  std::string field_codec;    // the field section's codec ("tt", "dct")
  int64_t mask_bytes = 0;     // the mask section's blocks
  std::string mask_codec;     // the mask section's codec ("mask-lossless", "mask-analytic")
  CompressStats stats;        // the codec's own account (errors measured by decoding)
};

// The experiments' mask of a space: lossless, with the mask codec's defaults. Encoded once per
// space (its context search is costly), then written with every rate.
Result<EncodedMask> encode_experiment_mask(const SampledSpace& space);

// REQUIRES: space.validate() is ok; mask = encode_experiment_mask(space).
Result<CompressedMap> compress_to_memory(const SampledSpace& space, const EncodedMask& mask, const RateControl& rate,
                                         FieldLayout layout, int threads);

// `model` sampled on `grid` straight into the streaming compressor (rate, FieldLayout::kBlocks8),
// the mask analytic: for spaces too large to hold in memory.
Result<CompressedMap> stream_to_memory(const RobotModel& model, const Grid& grid, const RateControl& rate, int threads);

// The file's whole grid decoded through a Reader on its bytes (field and mask), with the raw
// space's names. REQUIRES: map outlives nothing: the result owns its arrays.
Result<SampledSpace> decode_whole(const CompressedMap& map);

// A reader on the map's bytes. REQUIRES: map outlives the reader.
Result<std::unique_ptr<Reader>> open_map(const CompressedMap& map);

}  // namespace cspz::experiments
