#include "cspz/map_file.h"

#include <utility>

namespace cspz {
namespace {

// The mask section's layout for an encoded mask.
Result<SectionLayout> mask_layout(const EncodedMask& enc, int rank) {
  SectionLayout k;
  k.codec = std::string(mask_codec_name(enc.scheme));
  CSPZ_ASSIGN_OR_RETURN(k.codec_id, codec_id_of(Section::kMask, k.codec));
  k.block_edge.assign(enc.tiling.edge().begin(), enc.tiling.edge().begin() + rank);
  k.params = enc.metadata;
  return k;
}

// Writes the mask's blocks and commits the metadata for the field `r` and mask `enc`.
Status commit_map(const Grid& grid, const FieldInfo& info, const std::string& robot_json, const CompressResult& r,
                  const EncodedMask& enc, int64_t forbidden_voxels, ContainerWriter& writer) {
  for (size_t b = 0; b < enc.blocks.size(); ++b) {
    CSPZ_RETURN_IF_ERROR(writer.append_block(Section::kMask, static_cast<int64_t>(b), enc.blocks[b]));
  }
  ContainerMetadata m;
  m.grid = grid;
  m.info = info;
  m.robot_json = robot_json;
  m.forbidden_fraction =
      grid.size() > 0 ? static_cast<double>(forbidden_voxels) / static_cast<double>(grid.size()) : 0.0;
  SectionLayout& f = m.section(Section::kField);
  f.codec = r.codec;
  CSPZ_ASSIGN_OR_RETURN(f.codec_id, codec_id_of(Section::kField, r.codec));
  f.block_edge.assign(r.tiling.edge().begin(), r.tiling.edge().begin() + grid.rank());
  f.params = r.codec_params;
  CSPZ_ASSIGN_OR_RETURN(m.section(Section::kMask), mask_layout(enc, grid.rank()));
  return writer.commit(m);
}

MapSummary summary_of(CompressResult field, const EncodedMask& enc, int64_t forbidden_voxels) {
  MapSummary s;
  s.field = std::move(field);
  s.mask_scheme = enc.scheme;
  s.mask_codec = std::string(mask_codec_name(enc.scheme));
  s.mask_bytes = enc.block_bytes();
  s.mask_errors = enc.errors;
  s.forbidden_voxels = forbidden_voxels;
  return s;
}

}  // namespace

Result<MapSummary> write_map(const SampledSpace& space, const CompressOptions& field, const MaskOptions& mask,
                             ContainerWriter& writer) {
  CSPZ_ASSIGN_OR_RETURN(const EncodedMask enc, encode_mask(space, mask));
  return write_map(space, field, enc, writer);
}

Result<MapSummary> write_map(const SampledSpace& space, const CompressOptions& field, const EncodedMask& enc,
                             ContainerWriter& writer) {
  FieldSectionSink sink(writer);
  CSPZ_ASSIGN_OR_RETURN(CompressResult r, compress_field(space, field, sink));
  int64_t forbidden = 0;
  for (const uint8_t f : space.forbidden) forbidden += f;
  CSPZ_RETURN_IF_ERROR(commit_map(space.grid, space.info, space.robot_json, r, enc, forbidden, writer));
  return summary_of(std::move(r), enc, forbidden);
}

Result<MapSummary> commit_streamed_map(const Grid& grid, const FieldInfo& info, const std::string& robot_json,
                                       CompressResult field, const EncodedMask& mask, int64_t forbidden_voxels,
                                       ContainerWriter& writer) {
  CSPZ_RETURN_IF_ERROR(commit_map(grid, info, robot_json, field, mask, forbidden_voxels, writer));
  return summary_of(std::move(field), mask, forbidden_voxels);
}

}  // namespace cspz
