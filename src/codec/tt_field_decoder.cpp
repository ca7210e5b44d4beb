#include "codec/tt_field_decoder.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <new>
#include <vector>

#include "container/json_fields.h"

namespace cspz::detail {

namespace {

constexpr size_t kAlign = 64;
size_t round_up(size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

// The slot of a block in sparse form: this header, then the cores (doubles), the correction
// indices (int64) and values (doubles).
struct SparseSlotHeader {
  TtPayloadHeader header;
  size_t cores_offset;
  size_t index_offset;
  size_t value_offset;
};

// The most doubles the cores of a payload for `shape` may hold (read_tt_header's caps).
int64_t max_core_entries(int rank, const Coord& shape) {
  int64_t bond[kMaxRank + 1];
  bond[0] = bond[rank] = 1;
  for (int k = 1; k < rank; ++k) {
    int64_t left = 1, right = 1;
    for (int a = 0; a < k; ++a) left = std::min<int64_t>(left * shape[a], kMaxTtBondRank);
    for (int a = k; a < rank; ++a) right = std::min<int64_t>(right * shape[a], kMaxTtBondRank);
    bond[k] = std::min(left, right);
  }
  int64_t n = 0;
  for (int k = 0; k < rank; ++k) n += shape[k] * bond[k] * bond[k + 1];
  return n;
}

Status corrupt_block(const Status& st) { return st.with_context("field block 0"); }

}  // namespace

std::string TtCodecParams::to_json() const {
  nlohmann::json j;
  j["codec_version"] = codec_version;
  j["normalisation"] = normalisation;
  j["ranks"] = ranks;
  return j.dump();
}

Result<TtCodecParams> TtCodecParams::from_json(const std::string& json) {
  const auto j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return Status::corruption("tt codec parameters are not a JSON object");
  JsonFields fields = JsonFields::metadata(j, "sections.field.params");
  CSPZ_ASSIGN_OR_RETURN(const int64_t version, fields.int64("codec_version"));
  if (version != kTtCodecVersion) {
    return Status::unsupported("tt codec version " + std::to_string(version) + " (this cspz reads version " +
                               std::to_string(kTtCodecVersion) +
                               (version < kTtCodecVersion ? "; compress the space again" : "") + ")");
  }
  TtCodecParams p;
  p.codec_version = kTtCodecVersion;
  CSPZ_ASSIGN_OR_RETURN(p.normalisation, fields.number("normalisation"));
  CSPZ_ASSIGN_OR_RETURN(const std::vector<int64_t> ranks, fields.int64_array("ranks", kMaxRank - 1));
  for (const int64_t b : ranks) {
    if (b < 0 || b > kMaxTtBondRank) {
      return Status::corruption("tt codec parameters: a bond rank outside [0, " + std::to_string(kMaxTtBondRank) + "]");
    }
    p.ranks.push_back(static_cast<int>(b));
  }
  return p;
}

TtFieldDecoder::TtFieldDecoder(const TtCodecParams& params, const BlockTiling& tiling)
    : params_(params), tiling_(tiling) {}

Status TtFieldDecoder::read_header(std::span<const uint8_t> bytes, TtPayloadHeader* h) const {
  CSPZ_RETURN_IF_ERROR(corrupt_block(read_tt_header(bytes, tiling_.rank(), tiling_.grid_shape(), h)));
  if (params_.ranks.size() != static_cast<size_t>(tiling_.rank() - 1)) {
    return Status::corruption("tt field section: its parameters name no bond ranks for this grid");
  }
  for (int k = 1; k < tiling_.rank(); ++k) {
    if (h->bond[k] != params_.ranks[static_cast<size_t>(k - 1)]) {
      return Status::corruption("tt field block 0: bond rank " + std::to_string(k) + " is " +
                                std::to_string(h->bond[k]) + ", the section's parameters say " +
                                std::to_string(params_.ranks[static_cast<size_t>(k - 1)]));
    }
  }
  return Status::ok();
}

Status TtFieldDecoder::check_block(int64_t block) const {
  if (block != 0) return Status::invalid_argument("tt field block " + std::to_string(block) + " outside [0, 1)");
  return Status::ok();
}

size_t TtFieldDecoder::scratch_bytes() const {
  const int rank = tiling_.rank();
  if (params_.ranks.size() != static_cast<size_t>(rank - 1)) {
    return round_up(static_cast<size_t>(max_core_entries(rank, tiling_.grid_shape())) * sizeof(double));
  }
  // The section's ranks are the payload's (read_header holds them to it): the cores exactly.
  int64_t entries = 0;
  for (int k = 0; k < rank; ++k) {
    const int64_t left = k == 0 ? 1 : params_.ranks[static_cast<size_t>(k - 1)];
    const int64_t right = k == rank - 1 ? 1 : params_.ranks[static_cast<size_t>(k)];
    entries += tiling_.grid_shape()[k] * left * right;
  }
  return round_up(static_cast<size_t>(entries) * sizeof(double));
}

Status TtFieldDecoder::decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const {
  std::vector<uint8_t> scratch(scratch_bytes());
  return decode_block_with(block, bytes, out, scratch);
}

Status TtFieldDecoder::decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<float> out,
                                         std::span<uint8_t> scratch) const {
  CSPZ_RETURN_IF_ERROR(check_block(block));
  if (out.size() != static_cast<size_t>(tiling_.block_voxels(0))) {
    return Status::invalid_argument("tt field block 0: output of the wrong size");
  }
  if (bytes.empty()) {
    std::fill(out.begin(), out.end(), 0.0f);
    return Status::ok();
  }
  TtPayloadHeader h;
  CSPZ_RETURN_IF_ERROR(read_header(bytes, &h));
  const size_t core_bytes = static_cast<size_t>(h.total_core_entries()) * sizeof(double);
  if (core_bytes > scratch.size()) return Status::invalid_argument("tt field decoder: scratch too small");
  auto* cores = reinterpret_cast<double*>(scratch.data());
  TtStreamReader reader(bytes, h);
  CSPZ_RETURN_IF_ERROR(corrupt_block(reader.read_cores(cores)));
  const TtView tt = tt_view_of(h, cores, {}, {});
  // The corrections, read as the walk reaches them; value = product + correction as tt_value.
  Status status;
  int64_t left = h.corrections, next_index = -1;
  double next_value = 0.0;
  const auto advance = [&] {
    next_index = -1;
    if (left == 0 || !status.is_ok()) return;
    --left;
    status = reader.next_correction(&next_index, &next_value);
    if (!status.is_ok()) next_index = -1;
  };
  advance();
  for_each_tt_run(tt, [&](int64_t flat, const double* products, int64_t n) {
    float* o = out.data() + flat;
    // + 0.0 as tt_value adds a voxel's absent correction (it turns -0.0 into +0.0).
    for (int64_t c = 0; c < n; ++c) o[c] = static_cast<float>(products[c] + 0.0);
    while (next_index >= flat && next_index < flat + n) {
      o[next_index - flat] = static_cast<float>(products[next_index - flat] + next_value);
      advance();
    }
  });
  return corrupt_block(status);
}

size_t TtFieldDecoder::sparse_form_bytes(const TtPayloadHeader& h) {
  return round_up(sizeof(SparseSlotHeader)) + static_cast<size_t>(h.total_core_entries()) * sizeof(double) +
         static_cast<size_t>(h.corrections) * (sizeof(int64_t) + sizeof(double));
}

Status TtFieldDecoder::load_block(int64_t block, std::span<const uint8_t> bytes, uint64_t max_sparse_terms,
                                  std::span<uint8_t> slot, std::span<uint8_t> scratch, BlockForm* form) const {
  CSPZ_RETURN_IF_ERROR(check_block(block));
  if (!bytes.empty()) {
    TtPayloadHeader h;
    CSPZ_RETURN_IF_ERROR(read_header(bytes, &h));
    const size_t need = sparse_form_bytes(h);
    if (static_cast<uint64_t>(h.multiplies_per_voxel()) <= max_sparse_terms && need <= slot.size()) {
      SparseSlotHeader s{h, round_up(sizeof(SparseSlotHeader)), 0, 0};
      s.index_offset = s.cores_offset + static_cast<size_t>(h.total_core_entries()) * sizeof(double);
      s.value_offset = s.index_offset + static_cast<size_t>(h.corrections) * sizeof(int64_t);
      auto* placed = new (slot.data()) SparseSlotHeader(s);
      CSPZ_RETURN_IF_ERROR(
          corrupt_block(read_tt_body(bytes, placed->header, reinterpret_cast<double*>(slot.data() + s.cores_offset),
                                     reinterpret_cast<int64_t*>(slot.data() + s.index_offset),
                                     reinterpret_cast<double*>(slot.data() + s.value_offset))));
      *form = BlockForm::kSparse;
      return Status::ok();
    }
  }
  const auto voxels = static_cast<size_t>(tiling_.block_voxels(0));
  if (voxels * sizeof(float) > slot.size()) {
    return Status::invalid_argument("tt field block 0: its decoded " + std::to_string(voxels * sizeof(float)) +
                                    " bytes do not fit a slot of " + std::to_string(slot.size()) +
                                    " (and its sparse form does not either)");
  }
  CSPZ_RETURN_IF_ERROR(
      decode_block_with(0, bytes, std::span<float>(reinterpret_cast<float*>(slot.data()), voxels), scratch));
  *form = BlockForm::kDecoded;
  return Status::ok();
}

Result<size_t> TtFieldDecoder::sparse_bytes(int64_t block, std::span<const uint8_t> bytes) const {
  CSPZ_RETURN_IF_ERROR(check_block(block));
  if (bytes.empty()) return size_t{0};
  TtPayloadHeader h;
  CSPZ_RETURN_IF_ERROR(read_header(bytes, &h));
  return sparse_form_bytes(h);
}

TtView TtFieldDecoder::slot_view(const uint8_t* slot) const {
  const auto* s = reinterpret_cast<const SparseSlotHeader*>(slot);
  const auto n = static_cast<size_t>(s->header.corrections);
  return tt_view_of(s->header, reinterpret_cast<const double*>(slot + s->cores_offset),
                    {reinterpret_cast<const int64_t*>(slot + s->index_offset), n},
                    {reinterpret_cast<const double*>(slot + s->value_offset), n});
}

double TtFieldDecoder::sparse_value(const uint8_t* slot, const Coord& local) const {
  const TtView tt = slot_view(slot);
  int64_t flat = 0;
  for (int a = 0; a < tt.rank; ++a) flat = flat * tt.shape[a] + local[a];
  return tt_value(tt, local, flat);
}

uint64_t TtFieldDecoder::sparse_terms(const uint8_t* slot) const {
  return static_cast<uint64_t>(reinterpret_cast<const SparseSlotHeader*>(slot)->header.multiplies_per_voxel());
}

Result<std::unique_ptr<FieldDecoder>> make_tt_field_decoder(const DecoderContext& ctx) {
  const SectionLayout& layout = ctx.metadata.section(ctx.section);
  CSPZ_ASSIGN_OR_RETURN(TtCodecParams params, TtCodecParams::from_json(layout.params));
  const BlockTiling& t = ctx.tiling;
  if (t.rank() < 1) return Status::corruption("tt field section: empty tiling");
  if (params.ranks.size() != static_cast<size_t>(t.rank() - 1)) {
    return Status::corruption("tt field section: " + std::to_string(params.ranks.size()) + " bond ranks for " +
                              std::to_string(t.rank()) + " axes");
  }
  if (t.block_count() != 1) {
    return Status::corruption("tt field section: " + std::to_string(t.block_count()) +
                              " blocks (the codec stores the whole grid as one)");
  }
  return std::unique_ptr<FieldDecoder>(std::make_unique<TtFieldDecoder>(params, t));
}

}  // namespace cspz::detail
