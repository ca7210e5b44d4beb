#include "mask/mask_context_model.h"

#include <atomic>
#include <string>

#include "container/json_fields.h"
#include "core/parallel_for.h"
#include "mask/base64.h"
#include "mask/cell_tile_coder.h"
#include "mask/context_prior.h"
#include "mask/mixed_block_coder.h"
#include "mask/prior_table_coder.h"

namespace cspz::detail {

namespace {

// The model with `tmpl` and each primary context's prior from its counts on `blocks`.
MaskContextModel with_priors(const MaskContextTemplate& tmpl, std::span<const MaskBlockSample> blocks) {
  MaskContextModel m;
  m.tmpl = tmpl;
  std::vector<uint64_t> counts(2 * static_cast<size_t>(m.tmpl.primary_contexts()), 0);
  for (const MaskBlockSample& b : blocks) {
    if (b.cells != nullptr) {
      count_cell_tile_contexts(m.tmpl, *b.cells, counts);
    } else {
      count_mixed_block_contexts(m.tmpl, b.shape, b.voxels, counts);
    }
  }
  m.prior_codes.resize(static_cast<size_t>(m.tmpl.primary_contexts()));
  for (size_t c = 0; c < m.prior_codes.size(); ++c)
    m.prior_codes[c] = prior_code_from_counts(counts[2 * c], counts[2 * c + 1]);
  m.primary_p0 = prior_p0_of_codes(m.prior_codes);
  return m;
}

// What the section costs with model m: its metadata text and every block's code (the blocks
// coded on `threads` threads).
Result<int64_t> coded_bytes(const MaskContextModel& m, std::span<const MaskBlockSample> blocks, int threads) {
  std::atomic<int64_t> total{static_cast<int64_t>(m.to_json().dump().size())};
  CSPZ_RETURN_IF_ERROR(parallel_for(static_cast<int64_t>(blocks.size()), threads, [&](int64_t i) -> Status {
    const MaskBlockSample& b = blocks[static_cast<size_t>(i)];
    std::vector<uint8_t> code;
    if (b.cells != nullptr) {
      encode_cell_tile(m.tmpl, *b.cells, m.primary_p0, &code);
    } else {
      encode_mixed_block(m.tmpl, b.shape, b.voxels, m.primary_p0, &code);
    }
    total += static_cast<int64_t>(code.size());
    return Status::ok();
  }));
  return total.load();
}

// The search's primary length assumes one static model per context; with the mixing predictor
// a shorter primary context (fewer stored priors) often codes smaller. Try up to this many
// shorter lengths, stopping at the first that codes larger.
constexpr int kPrimaryLengthsTried = 3;

}  // namespace

Result<MaskContextModel> MaskContextModel::train(int rank, std::span<const MaskBlockSample> blocks, int threads,
                                                 int max_offsets) {
  MaskContextTemplate tmpl = choose_mask_context_template(rank, blocks, max_offsets);
  MaskContextModel best = with_priors(tmpl, blocks);
  CSPZ_ASSIGN_OR_RETURN(int64_t best_bytes, coded_bytes(best, blocks, threads));
  for (int shorter = 1; shorter <= kPrimaryLengthsTried && tmpl.primary > 0; ++shorter) {
    --tmpl.primary;
    MaskContextModel m = with_priors(tmpl, blocks);
    CSPZ_ASSIGN_OR_RETURN(const int64_t bytes, coded_bytes(m, blocks, threads));
    if (bytes >= best_bytes) break;
    best = std::move(m);
    best_bytes = bytes;
  }
  return best;
}

nlohmann::json MaskContextModel::to_json() const {
  nlohmann::json offsets = nlohmann::json::array();
  for (const MaskOffset& o : tmpl.offsets) {
    nlohmann::json row = nlohmann::json::array();
    for (int a = 0; a < tmpl.rank; ++a) row.push_back(static_cast<int>(o[a]));
    offsets.push_back(std::move(row));
  }
  return {{"template", std::move(offsets)},
          {"primary", tmpl.primary},
          {"priors", base64_encode(encode_prior_table(prior_codes))}};
}

Result<MaskContextModel> MaskContextModel::from_json(const nlohmann::json& j, int rank, std::string path) {
  if (!j.is_object()) return Status::corruption("mask context model is not a JSON object");
  JsonFields fields = JsonFields::metadata(j, std::move(path));
  CSPZ_ASSIGN_OR_RETURN(const int64_t primary, fields.int64("primary"));
  CSPZ_ASSIGN_OR_RETURN(const std::string priors, fields.string("priors"));
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* offsets, fields.member("template"));
  if (!offsets->is_array() || offsets->size() > static_cast<size_t>(kMaskTemplateMax))
    return Status::corruption("mask context template is not an array of at most " + std::to_string(kMaskTemplateMax) +
                              " offsets");
  MaskContextModel m;
  m.tmpl.rank = rank;
  if (primary < 0 || primary > kMaskPrimaryMax)
    return Status::corruption("mask context primary length is outside 0..12");
  m.tmpl.primary = static_cast<int>(primary);
  for (const nlohmann::json& row : *offsets) {
    if (!row.is_array() || row.size() != static_cast<size_t>(rank)) {
      return Status::corruption("mask context offset does not have one entry per axis");
    }
    MaskOffset o{};
    for (int a = 0; a < rank; ++a) {
      if (!row[static_cast<size_t>(a)].is_number_integer())
        return Status::corruption("mask context offset entry is not an integer");
      const int64_t v = row[static_cast<size_t>(a)].get<int64_t>();
      if (v < -kMaskOffsetReach || v > kMaskOffsetReach)
        return Status::corruption("mask context offset reaches beyond 2 voxels");
      o[a] = static_cast<int8_t>(v);
    }
    m.tmpl.offsets.push_back(o);
  }
  if (Status s = m.tmpl.validate(); !s) return Status::corruption(s.message());
  CSPZ_ASSIGN_OR_RETURN(const std::vector<uint8_t> coded, base64_decode(priors));
  CSPZ_ASSIGN_OR_RETURN(m.prior_codes, decode_prior_table(coded, static_cast<size_t>(m.tmpl.primary_contexts())));
  for (uint8_t c : m.prior_codes) {
    if (c > kPriorCodeMax && c != kPriorUnused)
      return Status::corruption("mask prior code " + std::to_string(c) + " is unknown");
  }
  m.primary_p0 = prior_p0_of_codes(m.prior_codes);
  return m;
}

}  // namespace cspz::detail
