#include "container/format.h"

#include <xxhash.h>
#include <algorithm>

#include "io/little_endian.h"

namespace cspz::detail {

uint64_t checksum(std::span<const uint8_t> bytes) { return XXH64(bytes.data(), bytes.size(), 0); }

std::array<uint8_t, kHeaderBytes> encode_header(uint32_t format_version) {
  std::array<uint8_t, kHeaderBytes> h{};
  std::copy(kMagic.begin(), kMagic.end(), h.begin());
  put_u32(&h[8], format_version);
  // flags (12..15) and reserved (16..23) stay 0
  put_u64(&h[24], checksum(std::span<const uint8_t>(h.data(), 24)));
  return h;
}

std::array<uint8_t, kFooterBytes> encode_footer(const Footer& f) {
  std::array<uint8_t, kFooterBytes> b{};
  put_u64(&b[0], f.metadata_offset);
  put_u64(&b[8], f.metadata_size);
  put_u64(&b[16], f.index_offset);
  put_u64(&b[24], f.index_size);
  put_u64(&b[32], f.metadata_checksum);
  put_u64(&b[40], f.index_checksum);
  put_u64(&b[48], checksum(std::span<const uint8_t>(b.data(), 48)));
  std::copy(kEndMagic.begin(), kEndMagic.end(), b.begin() + 56);
  return b;
}

}  // namespace cspz::detail
