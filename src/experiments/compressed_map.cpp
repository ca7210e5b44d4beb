#include "experiments/compressed_map.h"

#include <nlohmann/json.hpp>

#include "cspz/codec.h"
#include "cspz/container.h"
#include "cspz/file.h"
#include "cspz/mask.h"

namespace cspz::detail {
namespace {

std::vector<int64_t> edges_of(const BlockTiling& tiling) {
  return {tiling.edge().begin(), tiling.edge().begin() + tiling.rank()};
}

}  // namespace

Result<CompressedMap> compress_to_memory(const SampledSpace& space, const RateControl& rate, int threads) {
  CompressedMap map;
  CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(std::make_unique<MemoryAppendFile>(&map.file)));
  CompressOptions options;
  options.block_edge = {kExperimentBlockEdge};
  options.rate = rate;
  options.threads = threads;
  FieldSectionSink sink(*writer);
  CSPZ_ASSIGN_OR_RETURN(const CompressResult field, compress_field(space, options, sink));
  CSPZ_ASSIGN_OR_RETURN(const EncodedMask mask, encode_mask(space, MaskOptions{}));
  for (size_t b = 0; b < mask.blocks.size(); ++b) {
    CSPZ_RETURN_IF_ERROR(writer->append_block(Section::kMask, static_cast<int64_t>(b), mask.blocks[b]));
  }
  ContainerMetadata m;
  m.grid = space.grid;
  m.info = space.info;
  m.robot_json = space.robot_json;
  m.forbidden_fraction = space.forbidden_fraction();
  CSPZ_ASSIGN_OR_RETURN(const uint32_t field_id, codec_id_of(Section::kField, kDctCodecName));
  const std::string mask_codec(mask_codec_name(mask.scheme));
  CSPZ_ASSIGN_OR_RETURN(const uint32_t mask_id, codec_id_of(Section::kMask, mask_codec));
  m.section(Section::kField) = {kDctCodecName, field_id, edges_of(field.tiling),
                                nlohmann::json::parse(field.params.to_json())};
  m.section(Section::kMask) = {mask_codec, mask_id, edges_of(mask.tiling), mask.metadata};
  CSPZ_RETURN_IF_ERROR(writer->commit(m));
  map.stats = field.stats;
  map.field_bytes = field.stats.payload_bytes;
  map.mask_bytes = mask.block_bytes();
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
