// Editing container bytes for tests that build bad files and for the container fuzz target's
// mutator (tests/fuzz): little-endian fields, and resealing the checksums (with xxhash directly,
// not cspz's code) so that a reader gets past them to the check under test. Every function but
// with_entry takes any bytes, however damaged, and reads nothing outside them.
#pragma once

#include <xxhash.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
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

// Whether [at, at + n) lies in a file of `size` bytes.
inline bool inside(size_t size, uint64_t at, uint64_t n) { return at <= size && n <= size - at; }

// Recomputes the header checksum, the index checksum (when the footer's index range lies in
// the file) and the footer checksum. Does nothing to a file shorter than header + footer.
inline void reseal(std::vector<uint8_t>& b) {
  if (b.size() < 96) return;
  set_le64(b, 24, xxh(b, 0, 24));
  const size_t footer = b.size() - 64;
  const uint64_t index_at = le64(b, footer + 16), index_size = le64(b, footer + 24);
  if (inside(b.size(), index_at, index_size)) set_le64(b, footer + 40, xxh(b, index_at, index_size));
  set_le64(b, footer + 48, xxh(b, footer, 48));
}

// As reseal, and first every checksum inside: the metadata's and each index entry's whose
// range lies in the file (the entries of both sections, as many as the index holds).
inline void reseal_all(std::vector<uint8_t>& b) {
  if (b.size() < 96) return;
  const size_t footer = b.size() - 64;
  const uint64_t meta_at = le64(b, footer), meta_size = le64(b, footer + 8);
  if (inside(b.size(), meta_at, meta_size)) set_le64(b, footer + 32, xxh(b, meta_at, meta_size));
  const uint64_t index_at = le64(b, footer + 16), index_size = le64(b, footer + 24);
  if (inside(b.size(), index_at, index_size) && index_size >= 40) {
    for (uint64_t e = index_at + 40; e + 24 <= index_at + index_size; e += 24) {
      const uint64_t at = le64(b, e), size = le64(b, e + 8);
      if (inside(b.size(), at, size)) set_le64(b, e + 16, xxh(b, at, size));
    }
  }
  reseal(b);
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

// A container taken apart (by doc/format.md's layout, not cspz's reader), for tests that rewrite
// a file as a hostile writer would: change the metadata, drop or resize blocks, and join it
// again with every checksum recomputed.
struct ContainerParts {
  std::array<uint32_t, 2> codec_ids{};                      // field, mask
  std::array<std::vector<std::vector<uint8_t>>, 2> blocks;  // each section's blocks, in order
  std::string metadata;                                     // the JSON text
};

// The parts of `b`, or nothing when its footer, index or blocks do not lie in it.
inline std::optional<ContainerParts> split(const std::vector<uint8_t>& b) {
  if (b.size() < 96) return std::nullopt;
  ContainerParts p;
  const size_t footer = b.size() - 64;
  const uint64_t meta_at = le64(b, footer), meta_size = le64(b, footer + 8);
  const uint64_t i = le64(b, footer + 16), index_size = le64(b, footer + 24);
  if (!inside(b.size(), meta_at, meta_size) || !inside(b.size(), i, index_size) || index_size < 40) {
    return std::nullopt;
  }
  p.metadata.assign(b.begin() + static_cast<long>(meta_at), b.begin() + static_cast<long>(meta_at + meta_size));
  uint64_t entry = i + 40;
  for (size_t s = 0; s < 2; ++s) {
    p.codec_ids[s] = static_cast<uint32_t>(le64(b, i + 8 + 16 * s));
    const uint64_t n = le64(b, i + 16 + 16 * s);
    if (n > (i + index_size - entry) / 24) return std::nullopt;
    for (uint64_t k = 0; k < n; ++k, entry += 24) {
      const uint64_t at = le64(b, entry), size = le64(b, entry + 8);
      if (!inside(b.size(), at, size)) return std::nullopt;
      p.blocks[s].emplace_back(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + size));
    }
  }
  return p;
}

// The field's blocks, then the mask's, then the metadata, the index and the footer, sealed.
inline std::vector<uint8_t> join(const ContainerParts& p) {
  std::vector<uint8_t> b(32, 0);
  const uint8_t magic[8] = {0x89, 'C', 'S', 'P', 'Z', 0x0D, 0x0A, 0x1A};
  std::copy(magic, magic + 8, b.begin());
  set_le32(b, 8, 1);
  std::vector<uint8_t> index(40, 0);
  set_le32(index, 0, 2);
  std::vector<uint8_t> entries;
  for (size_t s = 0; s < 2; ++s) {
    set_le32(index, 8 + 16 * s, p.codec_ids[s]);
    set_le64(index, 16 + 16 * s, p.blocks[s].size());
    for (const auto& block : p.blocks[s]) {
      std::vector<uint8_t> e(24, 0);
      set_le64(e, 0, b.size());
      set_le64(e, 8, block.size());
      set_le64(e, 16, XXH64(block.data(), block.size(), 0));
      entries.insert(entries.end(), e.begin(), e.end());
      b.insert(b.end(), block.begin(), block.end());
    }
  }
  index.insert(index.end(), entries.begin(), entries.end());
  const size_t meta_at = b.size();
  b.insert(b.end(), p.metadata.begin(), p.metadata.end());
  const size_t index_at = b.size();
  b.insert(b.end(), index.begin(), index.end());
  std::vector<uint8_t> f(64, 0);
  set_le64(f, 0, meta_at);
  set_le64(f, 8, p.metadata.size());
  set_le64(f, 16, index_at);
  set_le64(f, 24, index.size());
  set_le64(f, 32, XXH64(p.metadata.data(), p.metadata.size(), 0));
  const uint8_t end_magic[8] = {'C', 'S', 'P', 'Z', '-', 'E', 'N', 'D'};
  std::copy(end_magic, end_magic + 8, f.begin() + 56);
  b.insert(b.end(), f.begin(), f.end());
  reseal(b);
  return b;
}

}  // namespace cspz::testing
