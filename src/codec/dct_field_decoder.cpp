#include "codec/dct_field_decoder.h"

#include "codec/block_payload.h"
#include "codec/block_reconstruct.h"
#include "codec/dct.h"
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

// Names the block in a failed status; builds no string on success (decoding allocates nothing).
Status in_block(Status st, int64_t block) {
  if (st.is_ok()) return st;
  return st.with_context("field block " + std::to_string(block));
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
  for (int a = 0; a < tiling.rank(); ++a) {
    const int64_t edge = tiling.edge()[a], last = tiling.grid_shape()[a] - (tiling.blocks_per_axis()[a] - 1) * edge;
    matrix_[a][0] = dct_matrix_double(edge).data();
    matrix_[a][1] = dct_matrix_double(last).data();
  }
}

Status DctFieldDecoder::load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms,
                                   std::span<uint8_t> slot, BlockForm* form) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const int rank = tiling_.rank();
  const Coord shape = tiling_.block_shape(block);
  ThreadDecodeState& st = thread_state();
  CSPZ_RETURN_IF_ERROR(in_block(read_block_payload(rank, shape, bytes, &st.block), block));
  if (has_sparse_form(st.block)) {
    const uint64_t terms = sparse_form_terms(st.block);
    if (terms <= max_sparse_terms && sparse_form_bytes(rank, shape, terms) <= slot.size()) {
      write_sparse_form(qs_, rank, shape, st.block, slot);
      *form = BlockForm::kSparse;
      return Status::ok();
    }
  }
  const auto voxels = static_cast<size_t>(tiling_.block_voxels(block));
  if (voxels * sizeof(float) > slot.size()) {
    return Status::invalid_argument("field block " + std::to_string(block) + ": its decoded " +
                                    std::to_string(voxels * sizeof(float)) + " bytes do not fit a slot of " +
                                    std::to_string(slot.size()) + " (and it has no sparse form that does)");
  }
  reconstruct_block(qs_, rank, shape, st.block, std::span<float>(reinterpret_cast<float*>(slot.data()), voxels), &st.scratch);
  *form = BlockForm::kDecoded;
  return Status::ok();
}

double DctFieldDecoder::sparse_value(const uint8_t* slot, const Coord& local) const {
  const SparseFormHeader& h = sparse_form_header(slot);
  const double* matrices[kMaxRank];
  for (int a = 0; a < h.rank; ++a) matrices[a] = matrix_[a][h.shape[a] == tiling_.edge()[a] ? 0 : 1];
  return sparse_form_value(slot, matrices, local);
}

uint64_t DctFieldDecoder::sparse_terms(const uint8_t* slot) const { return sparse_form_header(slot).terms; }

void DctFieldDecoder::reserve_thread_scratch() const {
  const auto n = static_cast<size_t>(tiling_.max_block_voxels());
  ThreadDecodeState& st = thread_state();
  // Reserved, not resized: the pages are touched only as far as blocks reach. The coefficient
  // tree and the inverse's scratch grow with a block's nonzeros and keep their capacity.
  st.block.raw.reserve(n);
}

Status DctFieldDecoder::decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const Coord shape = tiling_.block_shape(block);
  if (out.size() != static_cast<size_t>(tiling_.block_voxels(block))) {
    return Status::invalid_argument("field block " + std::to_string(block) + ": output of the wrong size");
  }
  ThreadDecodeState& st = thread_state();
  CSPZ_RETURN_IF_ERROR(in_block(read_block_payload(tiling_.rank(), shape, bytes, &st.block), block));
  reconstruct_block(qs_, tiling_.rank(), shape, st.block, out, &st.scratch);
  return Status::ok();
}

Status DctFieldDecoder::sparse_block(int64_t block, std::span<const uint8_t> bytes, SparseBlock* sparse) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const Coord shape = tiling_.block_shape(block);
  ThreadDecodeState& st = thread_state();
  CSPZ_RETURN_IF_ERROR(in_block(read_block_payload(tiling_.rank(), shape, bytes, &st.block), block));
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
