#include "cspz/raw_pack.h"

#include <vector>

#include "container/raw_codec.h"

namespace cspz {

Status pack_raw(const RawPackInput& input, const BoxSource& source, ContainerWriter& writer) {
  ContainerMetadata m;
  m.grid = input.grid;
  m.info = input.info;
  m.robot_json = input.robot_json;
  m.tool_version = input.tool_version;
  m.section(Section::kField) = {detail::kRawCodecName, detail::kRawFieldCodecId, input.field_edge, "{}"};
  m.section(Section::kMask) = {detail::kRawCodecName, detail::kRawMaskCodecId, input.mask_edge, "{}"};
  CSPZ_ASSIGN_OR_RETURN(const BlockTiling field_tiling, m.tiling(Section::kField));
  CSPZ_ASSIGN_OR_RETURN(const BlockTiling mask_tiling, m.tiling(Section::kMask));
  const bool same = field_tiling.edge() == mask_tiling.edge();

  std::vector<float> field;
  std::vector<uint8_t> forbidden;
  std::vector<uint8_t> bytes;
  int64_t forbidden_count = 0;
  auto pass = [&](const BlockTiling& tiling, bool write_field, bool write_mask) -> Status {
    for (int64_t b = 0; b < tiling.block_count(); ++b) {
      const auto n = static_cast<size_t>(tiling.block_voxels(b));
      field.resize(n);
      forbidden.resize(n);
      CSPZ_RETURN_IF_ERROR(source(tiling.block_box(b), field, forbidden));
      if (write_field) {
        detail::encode_raw_field_block(field, &bytes);
        CSPZ_RETURN_IF_ERROR(writer.append_block(Section::kField, b, bytes));
      }
      if (write_mask) {
        for (uint8_t f : forbidden) forbidden_count += f;
        detail::encode_raw_mask_block(forbidden, &bytes);
        CSPZ_RETURN_IF_ERROR(writer.append_block(Section::kMask, b, bytes));
      }
    }
    return Status::ok();
  };
  if (same) {
    CSPZ_RETURN_IF_ERROR(pass(field_tiling, true, true));
  } else {
    CSPZ_RETURN_IF_ERROR(pass(field_tiling, true, false));
    CSPZ_RETURN_IF_ERROR(pass(mask_tiling, false, true));
  }
  m.forbidden_fraction = static_cast<double>(forbidden_count) / static_cast<double>(input.grid.size());
  return writer.commit(m);
}

BoxSource box_source_of(const SampledSpace& space) {
  return [&space](const IndexBox& box, std::span<float> field, std::span<uint8_t> forbidden) {
    copy_box_out(space.grid, box, space.field.data(), field.data());
    copy_box_out(space.grid, box, space.forbidden.data(), forbidden.data());
    return Status::ok();
  };
}

}  // namespace cspz
