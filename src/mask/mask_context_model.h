// A section's context model for mixed blocks: the template, the prior code of every context,
// and the models primed from those codes that every block starts from.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "cspz/status.h"
#include "entropy/binary_range_coder.h"
#include "mask/context_search.h"
#include "mask/mixed_block_context.h"

namespace cspz::detail {

struct MaskContextModel {
  MaskContextTemplate tmpl;
  std::vector<uint8_t> prior_codes;  // one per context
  std::vector<AdaptiveBit> models;   // primed_models(prior_codes)

  // Chooses the template on `blocks` and sets each context's prior from its counts there.
  static MaskContextModel train(int rank, std::span<const MaskBlockSample> blocks);
  // {"template": [[offset per axis], ...], "priors": base64 of the prior codes}
  nlohmann::json to_json() const;
  // Corruption when the JSON is malformed, the template invalid for `rank`, or a code unknown.
  static Result<MaskContextModel> from_json(const nlohmann::json& j, int rank);
};

}  // namespace cspz::detail
