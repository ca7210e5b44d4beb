// Fuzz target: one block of a field codec (raw, dct, tt) decoded from (metadata, block bytes)
// (block_input.h), through decode_block_with and, for a codec with a sparse form, load_block
// and sparse_value. A block both paths decode must give the same values, bit for bit (signs of zero aside).
#include <algorithm>
#include <cmath>
#include <vector>

#include "aligned_bytes.h"
#include "block_input.h"
#include "fuzz_check.h"

namespace {

// The sparse form's values at the block's voxels against the decoded block `decoded`.
void check_sparse(const cspz::fuzz::BlockInput& in, const cspz::FieldDecoder& decoder, std::span<const float> decoded,
                  std::span<uint8_t> scratch) {
  const cspz::SparseFieldForm* sparse = decoder.sparse_form();
  if (sparse == nullptr) return;
  const cspz::fuzz::AlignedBytes slot(decoded.size() * sizeof(float) * 2);
  cspz::BlockForm form{};
  if (!sparse->load_block(in.block, in.bytes, decoded.size(), slot.span(), scratch, &form)) return;
  if (form != cspz::BlockForm::kSparse) return;
  const uint8_t* s = slot.span().data();
  const cspz::Coord shape = in.tiling.block_shape(in.block);
  const int rank = in.tiling.rank();
  // The voxels on the block's diagonal, at most 64.
  for (int64_t i = 0; i < 64; ++i) {
    cspz::Coord local{};
    int64_t flat = 0;
    for (int a = 0; a < rank; ++a) {
      local[a] = i % shape[a];
      flat = flat * shape[a] + local[a];
    }
    const float v = static_cast<float>(sparse->sparse_value(s, local)), d = decoded[static_cast<size_t>(flat)];
    CSPZ_FUZZ_CHECK(v == d || (std::isnan(v) && std::isnan(d)));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto in = cspz::fuzz::parse_block_input(std::span(data, size), cspz::Section::kField);
  if (!in) return 0;
  auto decoder = cspz::make_field_decoder(in->context());
  if (!decoder) return 0;
  const cspz::fuzz::AlignedBytes scratch((*decoder)->scratch_bytes());
  (*decoder)->prepare_scratch(scratch.span());
  std::vector<float> out(static_cast<size_t>(in->tiling.block_voxels(in->block)));
  if (!(*decoder)->decode_block_with(in->block, in->bytes, out, scratch.span())) return 0;
  check_sparse(*in, **decoder, out, scratch.span());
  return 0;
}
