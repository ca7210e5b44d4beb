// A section's context model for mixed blocks: the template (primary and secondary offsets), the
// prior code of every primary context, and the prior probabilities every block starts from.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cspz/status.h"
#include "mask/context_search.h"
#include "mask/mixed_block_context.h"

namespace cspz::detail {

struct MaskContextModel {
  MaskContextTemplate tmpl;
  std::vector<uint8_t> prior_codes;  // one per primary context
  std::vector<uint16_t> primary_p0;  // prior_p0_of_codes(prior_codes)

  // Chooses the template on `blocks` (context_search.h), then the primary length: the search's,
  // shortened by one offset at a time (at most 3) while that codes `blocks` plus the metadata
  // smaller; each primary context's prior comes from its counts on `blocks`. The trial codings
  // run on `threads` threads (MaskOptions::threads); the model does not depend on them. The
  // template takes at most `max_offsets` offsets.
  static Result<MaskContextModel> train(int rank, std::span<const MaskBlockSample> blocks, int threads,
                                        int max_offsets = kMaskTemplateMax);
  // {"template": [[offset per axis], ...], "primary": K, "priors": base64 of the range-coded
  // prior codes (prior_table_coder.h)}
  nlohmann::json to_json() const;
  // Corruption when the JSON is malformed, the template invalid for `rank`, or a code unknown.
  // `path`: where the object sits in the file's metadata, as errors name it.
  static Result<MaskContextModel> from_json(const nlohmann::json& j, int rank,
                                            std::string path = "sections.mask.params.context");
};

}  // namespace cspz::detail
