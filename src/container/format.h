// The fixed-size parts of format v1 (doc/format.md): header, footer, index layout, checksums.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace cspz::detail {

inline constexpr size_t kHeaderBytes = 32;
inline constexpr size_t kFooterBytes = 64;
inline constexpr size_t kIndexPreambleBytes = 8;  // section_count + reserved
inline constexpr size_t kSectionRowBytes = 16;    // codec_id + reserved + entry_count
inline constexpr size_t kIndexEntryBytes = 24;    // offset + size + checksum
inline constexpr size_t kSectionCount = 2;
inline constexpr size_t kIndexFixedBytes = kIndexPreambleBytes + kSectionCount * kSectionRowBytes;

inline constexpr std::array<uint8_t, 8> kMagic{0x89, 'C', 'S', 'P', 'Z', 0x0D, 0x0A, 0x1A};
inline constexpr std::array<uint8_t, 8> kEndMagic{'C', 'S', 'P', 'Z', '-', 'E', 'N', 'D'};

// XXH64 with seed 0.
uint64_t checksum(std::span<const uint8_t> bytes);

struct Footer {
  uint64_t metadata_offset = 0;
  uint64_t metadata_size = 0;
  uint64_t index_offset = 0;
  uint64_t index_size = 0;
  uint64_t metadata_checksum = 0;
  uint64_t index_checksum = 0;
};

std::array<uint8_t, kHeaderBytes> encode_header(uint32_t format_version);
std::array<uint8_t, kFooterBytes> encode_footer(const Footer& f);

}  // namespace cspz::detail
