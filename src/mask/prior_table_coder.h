// The section's prior codes (context_prior.h), range-coded for the metadata.
//
// Codes are coded in context order, each as its 8 bits, most significant first, down a binary
// tree of adaptive models (one per tree node) chosen also by the class of a reference code: for
// context c >= 2^(K-1) the code of c - 2^(K-1) (the context that differs only in the last, least
// informative, offset), else the previous code. Classes: unused, and codes in 0..59, 60..120,
// 121..180, 181..240.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/status.h"

namespace cspz::detail {

// REQUIRES: codes.size() is a power of two.
std::vector<uint8_t> encode_prior_table(std::span<const uint8_t> codes);

// Decodes `count` codes. Corruption when the bytes run out before them.
// REQUIRES: count is a power of two.
Result<std::vector<uint8_t>> decode_prior_table(std::span<const uint8_t> bytes, size_t count);

}  // namespace cspz::detail
