#include "codec/dct_field_decoder.h"

#include "codec/block_payload.h"
#include "codec/block_reconstruct.h"
#include "codec/rate_control.h"
#include "cspz/container.h"

namespace cspz::detail {

namespace {

struct ThreadDecodeState {
  QuantizedBlock block;
  ReconstructScratch scratch;
};

ThreadDecodeState& thread_state() {
  thread_local ThreadDecodeState state;
  return state;
}

Status in_range(const BlockTiling& tiling, int64_t block) {
  if (block >= 0 && block < tiling.block_count()) return Status::ok();
  return Status::invalid_argument("field block " + std::to_string(block) + " outside [0, " +
                                  std::to_string(tiling.block_count()) + ")");
}

}  // namespace

DctFieldDecoder::DctFieldDecoder(const FieldCodecParams& params, const BlockTiling& tiling)
    : params_(params), tiling_(tiling) {
  CompressOptions o;
  o.slope = params.slope;
  o.norm = params.norm;
  qs_ = quantizer_shape(o);
}

Status DctFieldDecoder::decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const Coord shape = tiling_.block_shape(block);
  if (out.size() != static_cast<size_t>(tiling_.block_voxels(block))) {
    return Status::invalid_argument("field block " + std::to_string(block) + ": output of the wrong size");
  }
  ThreadDecodeState& st = thread_state();
  CSPZ_RETURN_IF_ERROR(read_block_payload(tiling_.rank(), shape, bytes, &st.block)
                           .with_context("field block " + std::to_string(block)));
  reconstruct_block(qs_, tiling_.rank(), shape, st.block, out, &st.scratch);
  return Status::ok();
}

Status DctFieldDecoder::sparse_block(int64_t block, std::span<const uint8_t> bytes, SparseBlock* sparse) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const Coord shape = tiling_.block_shape(block);
  ThreadDecodeState& st = thread_state();
  CSPZ_RETURN_IF_ERROR(read_block_payload(tiling_.rank(), shape, bytes, &st.block)
                           .with_context("field block " + std::to_string(block)));
  sparse->assign(qs_, tiling_.rank(), shape, st.block);
  return Status::ok();
}

Status DctFieldDecoder::evaluate(int64_t block, std::span<const uint8_t> bytes, std::span<const Coord> local,
                                 std::span<double> values) const {
  thread_local SparseBlock sparse;
  CSPZ_RETURN_IF_ERROR(sparse_block(block, bytes, &sparse));
  const Coord shape = tiling_.block_shape(block);
  for (size_t i = 0; i < local.size(); ++i) {
    for (int a = 0; a < tiling_.rank(); ++a) {
      if (local[i][a] < 0 || local[i][a] >= shape[a]) {
        return Status::invalid_argument("voxel outside field block " + std::to_string(block));
      }
    }
    values[i] = sparse.value_at(local[i]);
  }
  return Status::ok();
}

Result<std::unique_ptr<FieldDecoder>> make_dct_field_decoder(const DecoderContext& ctx) {
  const SectionLayout& layout = ctx.metadata.section(ctx.section);
  CSPZ_ASSIGN_OR_RETURN(FieldCodecParams params, FieldCodecParams::from_json(layout.params.dump()));
  if (ctx.tiling.rank() < 1) return Status::corruption("dct field section: empty tiling");
  return std::unique_ptr<FieldDecoder>(std::make_unique<DctFieldDecoder>(params, ctx.tiling));
}

}  // namespace cspz::detail
