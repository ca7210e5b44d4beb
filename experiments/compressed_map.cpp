#include "experiments/compressed_map.h"

#include "cspz/container.h"
#include "cspz/file.h"
#include "cspz/map_file.h"
#include "cspz/sampler.h"

namespace cspz::experiments {

namespace {

CompressOptions experiment_options(const RateControl& rate, FieldLayout layout, int threads) {
  CompressOptions options;
  if (layout == FieldLayout::kBlocks8) {
    options.block_edge = {8};
  } else {
    options.codec = FieldCodec::kAuto;  // tt or the whole-axis DCT block, the smaller
  }
  options.fill.reset();
  options.rate = rate;
  options.threads = threads;
  return options;
}

CompressedMap summarised(std::vector<uint8_t> file, const MapSummary& summary) {
  CompressedMap map;
  map.file = std::move(file);
  map.stats = summary.field.stats;
  map.field_bytes = summary.field.stats.payload_bytes;
  map.field_codec = summary.field.codec;
  map.mask_bytes = summary.mask_bytes;
  map.mask_codec = summary.mask_codec;
  return map;
}

}  // namespace

Result<EncodedMask> encode_experiment_mask(const SampledSpace& space) { return encode_mask(space, MaskOptions{}); }

Result<CompressedMap> compress_to_memory(const SampledSpace& space, const EncodedMask& mask, const RateControl& rate,
                                         FieldLayout layout, int threads) {
  std::vector<uint8_t> file;
  CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(std::make_unique<MemoryAppendFile>(&file)));
  CSPZ_ASSIGN_OR_RETURN(const MapSummary summary,
                        write_map(space, experiment_options(rate, layout, threads), mask, *writer));
  writer.reset();
  return summarised(std::move(file), summary);
}

Result<CompressedMap> stream_to_memory(const RobotModel& model, const Grid& grid, const RateControl& rate,
                                       int threads) {
  std::vector<uint8_t> file;
  CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(std::make_unique<MemoryAppendFile>(&file)));
  SampleOptions sampling;
  sampling.threads = threads;
  CSPZ_ASSIGN_OR_RETURN(
      const MapSummary summary,
      write_sampled_map(model, grid, sampling, experiment_options(rate, FieldLayout::kBlocks8, threads), *writer));
  writer.reset();
  return summarised(std::move(file), summary);
}

Result<std::unique_ptr<Reader>> open_map(const CompressedMap& map) { return Reader::open_memory(map.file); }

Result<SampledSpace> decode_whole(const CompressedMap& map) {
  CSPZ_ASSIGN_OR_RETURN(const auto reader, open_map(map));
  SampledSpace s;
  s.grid = reader->grid();
  s.info = reader->metadata().info;
  s.robot_json = reader->metadata().robot_json;
  s.field.resize(static_cast<size_t>(s.grid.size()));
  s.forbidden.resize(static_cast<size_t>(s.grid.size()));
  CSPZ_RETURN_IF_ERROR(reader->read_box(s.grid.whole(), s.field, s.forbidden));
  return s;
}

}  // namespace cspz::experiments
