#include "cspz/box_decoder.h"

#include <algorithm>
#include <cstring>

#include "cspz/limits.h"

namespace cspz {

namespace {

IndexBox intersect(int rank, const IndexBox& a, const IndexBox& b) {
  IndexBox r;
  for (int i = 0; i < rank; ++i) {
    r.lo[i] = std::max(a.lo[i], b.lo[i]);
    r.hi[i] = std::max(r.lo[i], std::min(a.hi[i], b.hi[i]));
  }
  return r;
}

Coord extent(int rank, const IndexBox& box) {
  Coord c;
  c.fill(1);
  for (int i = 0; i < rank; ++i) c[i] = box.hi[i] - box.lo[i];
  return c;
}

// Copies the part `part` of a block (dense over `block_box`) into `out` (dense over `box`).
template <typename T>
void copy_part(int rank, const IndexBox& part, const IndexBox& block_box, const T* block, const IndexBox& box, T* out) {
  const Coord box_shape = extent(rank, box);
  Coord box_strides;
  box_strides.fill(0);
  int64_t s = 1;
  for (int a = rank - 1; a >= 0; --a) {
    box_strides[a] = s;
    s *= box_shape[a];
  }
  const Coord block_shape = extent(rank, block_box);
  // The runs of `part` inside the block, in C order; the matching offset in `out` follows from
  // the run's start coordinate, which advances in the same C order.
  Coord at = part.lo;
  for_each_box_run(rank, part, block_box.lo, block_shape, [&](int64_t src, int64_t, int64_t run) {
    int64_t dst = 0;
    for (int a = 0; a < rank; ++a) dst += (at[a] - box.lo[a]) * box_strides[a];
    std::memcpy(out + dst, block + src, static_cast<size_t>(run) * sizeof(T));
    for (int a = rank - 2; a >= 0; --a) {
      if (++at[a] < part.hi[a]) break;
      at[a] = part.lo[a];
    }
  });
}

}  // namespace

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
    copy_part(rank, intersect(rank, box, block_box), block_box, state.voxels.data(), box, out.data());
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
