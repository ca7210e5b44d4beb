#include "experiments/compressed_map.h"

#include "cspz/container.h"
#include "cspz/file.h"
#include "cspz/map_file.h"

namespace cspz::detail {

Result<CompressedMap> compress_to_memory(const SampledSpace& space, const RateControl& rate, int threads) {
  CompressedMap map;
  CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(std::make_unique<MemoryAppendFile>(&map.file)));
  CompressOptions options;
  options.block_edge = {kExperimentBlockEdge};
  options.rate = rate;
  options.threads = threads;
  CSPZ_ASSIGN_OR_RETURN(const MapSummary summary, write_map(space, options, MaskOptions{}, *writer));
  map.stats = summary.field.stats;
  map.field_bytes = summary.field.stats.payload_bytes;
  map.mask_bytes = summary.mask_bytes;
  return map;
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

}  // namespace cspz::detail
