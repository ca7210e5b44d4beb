#include "mask/prior_table_coder.h"

#include <array>

#include "entropy/binary_range_coder.h"
#include "mask/context_prior.h"

namespace cspz::detail {

namespace {

constexpr int kClasses = 5;
constexpr int kRateShift = 5;

int code_class(uint8_t code) {
  if (code == kPriorUnused) return 0;
  return 1 + (code >= 60) + (code >= 121) + (code >= 181);
}

// The tree models for one table; `reference(c)` gives the class context of code c.
struct PriorTreeModels {
  std::array<std::array<AdaptiveBit, 256>, kClasses> node;
  PriorTreeModels() {
    for (auto& cls : node) cls.fill(AdaptiveBit(kRateShift));
  }
};

size_t reference_of(size_t c, size_t count) {
  const size_t half = count / 2;
  return c >= half && half > 0 ? c - half : c - 1;
}

}  // namespace

std::vector<uint8_t> encode_prior_table(std::span<const uint8_t> codes) {
  std::vector<uint8_t> out;
  BinaryRangeEncoder enc(&out);
  PriorTreeModels m;
  for (size_t c = 0; c < codes.size(); ++c) {
    const int cls = c == 0 ? 0 : code_class(codes[reference_of(c, codes.size())]);
    uint32_t node = 1;
    for (int b = 7; b >= 0; --b) {
      const int bit = (codes[c] >> b) & 1;
      enc.encode(m.node[static_cast<size_t>(cls)][node], bit);
      node = 2 * node + static_cast<uint32_t>(bit);
    }
  }
  enc.finish();
  return out;
}

Result<std::vector<uint8_t>> decode_prior_table(std::span<const uint8_t> bytes, size_t count) {
  std::vector<uint8_t> codes(count);
  BinaryRangeDecoder dec(bytes);
  PriorTreeModels m;
  for (size_t c = 0; c < count; ++c) {
    const int cls = c == 0 ? 0 : code_class(codes[reference_of(c, count)]);
    uint32_t node = 1;
    for (int b = 7; b >= 0; --b)
      node = 2 * node + static_cast<uint32_t>(dec.decode(m.node[static_cast<size_t>(cls)][node]));
    codes[c] = static_cast<uint8_t>(node - 256);
  }
  if (dec.overrun()) return Status::corruption("mask prior table ends before its codes do");
  return codes;
}

}  // namespace cspz::detail
