#include "codec/dct_field_decoder.h"

#include <algorithm>
#include <cstdlib>
#include <memory_resource>

#include "codec/block_payload.h"
#include "codec/block_reconstruct.h"
#include "codec/coefficient_coder.h"
#include "codec/dct.h"
#include "codec/rate_control.h"
#include "cspz/container.h"

namespace cspz::detail {

namespace {

constexpr size_t kScratchAlignment = 64;

size_t round_up(size_t n) { return (n + kScratchAlignment - 1) / kScratchAlignment * kScratchAlignment; }

// The scratch starts with the coefficient models; the arena follows.
size_t models_part() { return round_up(coefficient_models_bytes()); }

// A parse and the inverse transform's buffers in a scratch's arena, for one call. What does not
// fit the arena comes from the heap (only blocks larger than the scratch was sized for).
struct ArenaDecode {
  ArenaDecode(std::span<uint8_t> scratch, bool reserve_full_box)
      : memory(scratch.data() + models_part(), scratch.size() - models_part(), std::pmr::new_delete_resource()),
        block(&memory, reserve_full_box),
        reconstruct(&memory),
        models(scratch.first(coefficient_models_bytes())) {}
  std::pmr::monotonic_buffer_resource memory;
  QuantizedBlock block;
  ReconstructScratch reconstruct;
  std::span<uint8_t> models;
};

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

// The shape of the tiling's largest block.
Coord largest_block(const BlockTiling& tiling) {
  Coord s{};
  for (int a = 0; a < kMaxRank; ++a) s[a] = a < tiling.rank() ? std::min(tiling.edge()[a], tiling.grid_shape()[a]) : 1;
  return s;
}

struct FreeAligned {
  void operator()(uint8_t* p) const { std::free(p); }
};

}  // namespace

DctFieldDecoder::DctFieldDecoder(const FieldCodecParams& params, const BlockTiling& tiling)
    : params_(params), tiling_(tiling) {
  CompressOptions o;
  o.slope = params.slope;
  o.norm = params.norm;
  qs_ = quantizer_shape(o);
  for (int a = 0; a < tiling.rank(); ++a) {
    const int64_t edge = tiling.edge()[a], last = tiling.grid_shape()[a] - (tiling.blocks_per_axis()[a] - 1) * edge;
    matrix_[a][0] = dct_matrix_float(edge).data();
    matrix_[a][1] = dct_matrix_float(last).data();
  }
}

size_t DctFieldDecoder::arena_bytes() const {
  // A block is raw or coefficients, never both: the arena holds the larger of the two.
  const int rank = tiling_.rank();
  const Coord shape = largest_block(tiling_);
  const size_t raw = static_cast<size_t>(tiling_.max_block_voxels()) * sizeof(float) + kScratchAlignment;
  const size_t coefficients = CoefficientTree::full_box_bytes(rank, shape) + ReconstructScratch::bytes_for(rank, shape);
  return std::max(raw, coefficients);
}

bool DctFieldDecoder::reserves_full_box() const { return models_part() + arena_bytes() <= kMaxScratchBytes; }

size_t DctFieldDecoder::scratch_bytes() const {
  return round_up(std::min(models_part() + arena_bytes(), kMaxScratchBytes));
}

std::span<uint8_t> DctFieldDecoder::thread_scratch() const {
  thread_local std::unique_ptr<uint8_t, FreeAligned> memory;
  thread_local size_t size = 0;
  const size_t need = scratch_bytes();
  if (size < need) {
    // Not initialised: the pages become resident only as far as decodes reach.
    memory.reset(static_cast<uint8_t*>(std::aligned_alloc(kScratchAlignment, need)));
    size = memory ? need : 0;
  }
  return {memory.get(), size};
}

Status DctFieldDecoder::load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms,
                                   std::span<uint8_t> slot, std::span<uint8_t> scratch, BlockForm* form) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const int rank = tiling_.rank();
  const Coord shape = tiling_.block_shape(block);
  ArenaDecode d(scratch, reserves_full_box());
  CSPZ_RETURN_IF_ERROR(in_block(read_block_payload(rank, shape, bytes, &d.block, d.models), block));
  if (has_sparse_form(d.block)) {
    const uint64_t terms = sparse_form_terms(d.block);
    if (terms <= max_sparse_terms && sparse_form_bytes(rank, shape, terms) <= slot.size()) {
      write_sparse_form(qs_, rank, shape, d.block, slot);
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
  reconstruct_block(qs_, rank, shape, d.block, std::span<float>(reinterpret_cast<float*>(slot.data()), voxels),
                    &d.reconstruct);
  *form = BlockForm::kDecoded;
  return Status::ok();
}

double DctFieldDecoder::sparse_value(const uint8_t* slot, const Coord& local) const {
  const SparseFormHeader& h = sparse_form_header(slot);
  const float* matrices[kMaxRank];
  for (int a = 0; a < h.rank; ++a) matrices[a] = matrix_[a][h.shape[a] == tiling_.edge()[a] ? 0 : 1];
  return sparse_form_value(slot, matrices, local);
}

uint64_t DctFieldDecoder::sparse_terms(const uint8_t* slot) const { return sparse_form_header(slot).terms; }

Status DctFieldDecoder::decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const {
  const std::span<uint8_t> scratch = thread_scratch();
  if (scratch.empty()) return Status::internal("field decoder: no memory for its scratch");
  return decode_block_with(block, bytes, out, scratch);
}

Status DctFieldDecoder::decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<float> out,
                                          std::span<uint8_t> scratch) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const Coord shape = tiling_.block_shape(block);
  if (out.size() != static_cast<size_t>(tiling_.block_voxels(block))) {
    return Status::invalid_argument("field block " + std::to_string(block) + ": output of the wrong size");
  }
  ArenaDecode d(scratch, reserves_full_box());
  CSPZ_RETURN_IF_ERROR(in_block(read_block_payload(tiling_.rank(), shape, bytes, &d.block, d.models), block));
  reconstruct_block(qs_, tiling_.rank(), shape, d.block, out, &d.reconstruct);
  return Status::ok();
}

Status DctFieldDecoder::sparse_block(int64_t block, std::span<const uint8_t> bytes, SparseBlock* sparse) const {
  CSPZ_RETURN_IF_ERROR(in_range(tiling_, block));
  const Coord shape = tiling_.block_shape(block);
  const std::span<uint8_t> scratch = thread_scratch();
  if (scratch.empty()) return Status::internal("field decoder: no memory for its scratch");
  ArenaDecode d(scratch, reserves_full_box());
  CSPZ_RETURN_IF_ERROR(in_block(read_block_payload(tiling_.rank(), shape, bytes, &d.block, d.models), block));
  sparse->assign(qs_, tiling_.rank(), shape, d.block);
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

Status check_dct_edges(const BlockTiling& tiling, const std::string& what) {
  for (int a = 0; a < tiling.rank(); ++a) {
    if (tiling.edge()[a] > kMaxDctEdge) {
      return Status::unsupported(what + ": block edge " + std::to_string(tiling.edge()[a]) + " on axis " +
                                 std::to_string(a + 1) + " is more than the " + std::to_string(kMaxDctEdge) +
                                 " a DCT block may span (doc/format.md, \"Limits\")");
    }
  }
  return Status::ok();
}

Result<std::unique_ptr<FieldDecoder>> make_dct_field_decoder(const DecoderContext& ctx) {
  const SectionLayout& layout = ctx.metadata.section(ctx.section);
  CSPZ_ASSIGN_OR_RETURN(FieldCodecParams params, FieldCodecParams::from_json(layout.params));
  if (ctx.tiling.rank() < 1) return Status::corruption("dct field section: empty tiling");
  CSPZ_RETURN_IF_ERROR(check_dct_edges(ctx.tiling, "dct field section"));
  return std::unique_ptr<FieldDecoder>(std::make_unique<DctFieldDecoder>(params, ctx.tiling));
}

}  // namespace cspz::detail
