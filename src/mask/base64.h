// Base64 (RFC 4648, with padding) for byte tables carried in JSON metadata.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cspz/status.h"

namespace cspz::detail {

std::string base64_encode(std::span<const uint8_t> bytes);
// Corruption on a character outside the alphabet or a length that is not a multiple of 4.
Result<std::vector<uint8_t>> base64_decode(std::string_view text);

}  // namespace cspz::detail
