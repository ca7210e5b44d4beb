#include "cspz/box_decoder.h"

#include <algorithm>
#include <cstring>

#include "cspz/limits.h"

namespace cspz {

BoxDecoder::BoxDecoder(const ContainerReader& reader, std::unique_ptr<FieldDecoder> field,
                       std::unique_ptr<MaskDecoder> mask)
    : reader_(reader), field_decoder_(std::move(field)), mask_decoder_(std::move(mask)) {
  field_.decoder = field_decoder_.get();
  mask_.decoder = mask_decoder_.get();
  field_.voxels.resize(static_cast<size_t>(reader.tiling(Section::kField).max_block_voxels()));
  mask_.voxels.resize(static_cast<size_t>(reader.tiling(Section::kMask).max_block_voxels()));
  if (!reader.file().reads_in_place()) {
    scratch_.resize(
        static_cast<size_t>(std::max(reader.max_block_bytes(Section::kField), reader.max_block_bytes(Section::kMask))));
  }
}

Result<std::unique_ptr<BoxDecoder>> BoxDecoder::make(const ContainerReader& reader) {
  CSPZ_ASSIGN_OR_RETURN(auto field, make_field_decoder(reader));
  CSPZ_ASSIGN_OR_RETURN(auto mask, make_mask_decoder(reader));
  return std::make_unique<BoxDecoder>(reader, std::move(field), std::move(mask));
}

template <typename T, typename Decoder>
Status BoxDecoder::decode_section(Section s, SectionState<T, Decoder>& state, const IndexBox& box, std::span<T> out) {
  const BlockTiling& tiling = reader_.tiling(s);
  const int rank = tiling.rank();
  blocks_.clear();
  tiling.blocks_in_box(box, &blocks_);
  for (const int64_t b : blocks_) {
    const auto n = static_cast<size_t>(tiling.block_voxels(b));
    if (state.cached_block != b) {
      state.cached_block = -1;
      std::span<const uint8_t> bytes;
      CSPZ_RETURN_IF_ERROR(reader_.read_block(s, b, scratch_.data(), &bytes));
      Status st = state.decoder->decode_block(b, bytes, std::span<T>(state.voxels.data(), n));
      if (!st.is_ok()) return st.with_context(reader_.file().name());
      state.cached_block = b;
    }
    const IndexBox block_box = tiling.block_box(b);
    copy_box_part(rank, intersection(rank, box, block_box), block_box, state.voxels.data(), box, out.data());
  }
  return Status::ok();
}

Status BoxDecoder::decode_box(const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden) {
  CSPZ_RETURN_IF_ERROR(decode_section(Section::kField, field_, box, field));
  return decode_section(Section::kMask, mask_, box, forbidden);
}

Result<SampledSpace> decode_space(const ContainerReader& reader) {
  const ContainerMetadata& m = reader.metadata();
  if (m.grid.size() > kMaxWholeDecodeVoxels) {
    return Status::unsupported(reader.file().name() + ": the whole space of " + std::to_string(m.grid.size()) +
                               " voxels is more than the " + std::to_string(kMaxWholeDecodeVoxels) +
                               " a whole decode holds in memory; read it by region (cspz::Reader)");
  }
  SampledSpace space;
  space.grid = m.grid;
  space.info = m.info;
  space.robot_json = m.robot_json;
  space.field.resize(static_cast<size_t>(m.grid.size()));
  space.forbidden.resize(static_cast<size_t>(m.grid.size()));
  CSPZ_ASSIGN_OR_RETURN(auto decoder, BoxDecoder::make(reader));
  CSPZ_RETURN_IF_ERROR(decoder->decode_box(m.grid.whole(), space.field, space.forbidden));
  return space;
}

}  // namespace cspz
