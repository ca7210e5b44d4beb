// Editing container bytes for tests that build bad files: little-endian fields, and resealing
// the header, index and footer checksums (with xxhash directly, not cspz's code) so that a
// reader gets past them to the check under test.
#pragma once

#include <xxhash.h>

#include <cstdint>
#include <vector>

namespace cspz::testing {

inline uint64_t le64(const std::vector<uint8_t>& b, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(b[at + i]) << (8 * i);
  return v;
}
inline void set_le64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void set_le32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
inline uint64_t xxh(const std::vector<uint8_t>& b, size_t at, size_t n) { return XXH64(b.data() + at, n, 0); }

// Recomputes the header checksum, the index checksum (when the footer's index range lies in
// the file) and the footer checksum.
inline void reseal(std::vector<uint8_t>& b) {
  set_le64(b, 24, xxh(b, 0, 24));
  const size_t footer = b.size() - 64;
  const uint64_t index_at = le64(b, footer + 16), index_size = le64(b, footer + 24);
  if (index_at <= b.size() && index_size <= b.size() - index_at) set_le64(b, footer + 40, xxh(b, index_at, index_size));
  set_le64(b, footer + 48, xxh(b, footer, 48));
}

// The index's offset, read from the footer.
inline size_t index_offset(const std::vector<uint8_t>& b) { return static_cast<size_t>(le64(b, b.size() - 64 + 16)); }

// Sets entry `k` (counted over both sections, the field's first) and reseals.
inline std::vector<uint8_t> with_entry(std::vector<uint8_t> b, size_t k, uint64_t offset, uint64_t size) {
  const size_t i = index_offset(b);
  set_le64(b, i + 40 + 24 * k, offset);
  set_le64(b, i + 48 + 24 * k, size);
  reseal(b);
  return b;
}

}  // namespace cspz::testing
