// Opening a container: the checks of doc/format.md, "What a reader must reject", in order.
#include <algorithm>
#include <vector>

#include "container/format.h"
#include "container/limits.h"
#include "cspz/container.h"
#include "io/little_endian.h"

namespace cspz {

namespace {

std::string hex(uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<size_t>(i)] = digits[v & 15];
  return s;
}

std::string block_label(Section s, int64_t block, uint64_t offset) {
  return std::string(section_name(s)) + " block " + std::to_string(block) + " at byte " + std::to_string(offset);
}

}  // namespace

// Parses and checks the fixed parts of a file into a ContainerReader.
class ContainerOpener {
 public:
  explicit ContainerOpener(std::shared_ptr<RandomAccessFile> file) : file_(std::move(file)) {}

  Result<std::unique_ptr<ContainerReader>> open() {
    auto r = std::make_unique<ContainerReader>();
    r->file_ = file_;
    Status st = open_into(*r);
    if (!st.is_ok()) return st.with_context(file_->name());
    return r;
  }

 private:
  Status read(uint64_t offset, uint64_t n, std::span<const uint8_t>* out) {
    if (!file_->reads_in_place()) scratch_.emplace_back(static_cast<size_t>(n));
    return file_->read(offset, static_cast<size_t>(n), out, file_->reads_in_place() ? nullptr : scratch_.back().data());
  }

  Status open_into(ContainerReader& r) {
    const uint64_t size = file_->size();
    if (size == 0) return Status::corruption("empty file, not a cspz container");
    if (size < detail::kHeaderBytes + detail::kFooterBytes) {
      return Status::corruption("too short for a cspz container (" + std::to_string(size) + " bytes)");
    }
    std::span<const uint8_t> header;
    CSPZ_RETURN_IF_ERROR(read(0, detail::kHeaderBytes, &header));
    CSPZ_RETURN_IF_ERROR(check_header(header));

    std::span<const uint8_t> fb;
    const uint64_t footer_at = size - detail::kFooterBytes;
    CSPZ_RETURN_IF_ERROR(read(footer_at, detail::kFooterBytes, &fb));
    if (!std::equal(detail::kEndMagic.begin(), detail::kEndMagic.end(), fb.begin() + 56)) {
      return Status::corruption("no footer at byte " + std::to_string(footer_at) + " (file truncated?)");
    }
    if (detail::get_u64(&fb[48]) != detail::checksum(fb.first(48))) {
      return Status::corruption("footer at byte " + std::to_string(footer_at) + ": checksum mismatch");
    }
    detail::Footer f{detail::get_u64(&fb[0]),  detail::get_u64(&fb[8]),  detail::get_u64(&fb[16]),
                     detail::get_u64(&fb[24]), detail::get_u64(&fb[32]), detail::get_u64(&fb[40])};
    // Tight layout: header | blocks | metadata [M, I) | index [I, F) | footer.
    if (f.index_offset > footer_at || f.index_size != footer_at - f.index_offset) {
      return Status::corruption("footer: the index (" + std::to_string(f.index_size) + " bytes at byte " +
                                std::to_string(f.index_offset) + ") does not end at the footer (byte " +
                                std::to_string(footer_at) + ")");
    }
    if (f.metadata_offset < detail::kHeaderBytes || f.metadata_offset > f.index_offset ||
        f.metadata_size != f.index_offset - f.metadata_offset) {
      return Status::corruption("footer: the metadata (" + std::to_string(f.metadata_size) + " bytes at byte " +
                                std::to_string(f.metadata_offset) + ") does not end at the index (byte " +
                                std::to_string(f.index_offset) + ")");
    }
    std::span<const uint8_t> index;
    CSPZ_RETURN_IF_ERROR(read(f.index_offset, f.index_size, &index));
    if (detail::checksum(index) != f.index_checksum) {
      return Status::corruption("index at byte " + std::to_string(f.index_offset) + ": checksum mismatch");
    }
    std::array<uint32_t, 2> codec_ids{};
    CSPZ_RETURN_IF_ERROR(parse_index(index, f.metadata_offset, r, &codec_ids));

    std::span<const uint8_t> meta;
    CSPZ_RETURN_IF_ERROR(read(f.metadata_offset, f.metadata_size, &meta));
    if (detail::checksum(meta) != f.metadata_checksum) {
      return Status::corruption("metadata at byte " + std::to_string(f.metadata_offset) + ": checksum mismatch");
    }
    CSPZ_ASSIGN_OR_RETURN(r.metadata_, ContainerMetadata::from_json(
                                           std::string_view(reinterpret_cast<const char*>(meta.data()), meta.size())));
    CSPZ_RETURN_IF_ERROR(detail::check_grid_limits(r.metadata_.grid));
    for (Section s : kSections) {
      const auto i = static_cast<size_t>(s);
      if (r.metadata_.section(s).codec_id != codec_ids[i]) {
        return Status::corruption(std::string(section_name(s)) + " section: codec id " + std::to_string(codec_ids[i]) +
                                  " in the index, " + std::to_string(r.metadata_.section(s).codec_id) +
                                  " in the metadata");
      }
      r.tilings_[i] = r.metadata_.tiling(s).value();  // from_json checked it
      CSPZ_RETURN_IF_ERROR(detail::check_tiling_limits(r.tilings_[i], detail::decoded_voxel_bytes(s),
                                                       std::string(section_name(s)) + " section"));
      const auto n = static_cast<int64_t>(r.entries_[i].size());
      if (n != 0 && n != r.tilings_[i].block_count()) {
        return Status::corruption(std::string(section_name(s)) + " section holds " + std::to_string(n) +
                                  " blocks, its tiling " + std::to_string(r.tilings_[i].block_count()));
      }
    }
    return Status::ok();
  }

  static Status check_header(std::span<const uint8_t> h) {
    if (!std::equal(detail::kMagic.begin(), detail::kMagic.end(), h.begin())) {
      return Status::corruption("not a cspz container (wrong magic)");
    }
    const uint32_t version = detail::get_u32(&h[8]);
    if (version == 0) return Status::corruption("format version 0 does not exist");
    if (version > kFormatVersion) {
      return Status::unsupported("format version " + std::to_string(version) + " was written by a newer cspz (this " +
                                 "one reads up to version " + std::to_string(kFormatVersion) + ")");
    }
    const uint32_t flags = detail::get_u32(&h[12]);
    if (flags != 0) return Status::corruption("header: reserved flag bits set (0x" + hex(flags).substr(8) + ")");
    if (detail::get_u64(&h[16]) != 0) return Status::corruption("header: reserved field at byte 16 is not 0");
    if (detail::get_u64(&h[24]) != detail::checksum(h.first(24)))
      return Status::corruption("header: checksum mismatch");
    return Status::ok();
  }

  // Fills r.entries_, section_bytes_, max_block_bytes_; checks that the blocks tile [32, block_end).
  static Status parse_index(std::span<const uint8_t> index, uint64_t block_end, ContainerReader& r,
                            std::array<uint32_t, 2>* codec_ids) {
    if (index.size() < detail::kIndexFixedBytes) return Status::corruption("index is too short");
    if (detail::get_u32(&index[0]) != detail::kSectionCount) {
      return Status::corruption("index lists " + std::to_string(detail::get_u32(&index[0])) + " sections, not 2");
    }
    if (detail::get_u32(&index[4]) != 0) return Status::corruption("index: reserved field is not 0");
    const uint64_t room = (index.size() - detail::kIndexFixedBytes) / detail::kIndexEntryBytes;
    std::array<uint64_t, 2> counts{};
    for (size_t i = 0; i < detail::kSectionCount; ++i) {
      const uint8_t* row = &index[detail::kIndexPreambleBytes + i * detail::kSectionRowBytes];
      (*codec_ids)[i] = detail::get_u32(row);
      if (detail::get_u32(row + 4) != 0) return Status::corruption("index: reserved field is not 0");
      counts[i] = detail::get_u64(row + 8);
      if (counts[i] > room) return Status::corruption("index: entry count " + std::to_string(counts[i]) + " too large");
    }
    if (counts[0] + counts[1] != room || index.size() != detail::kIndexFixedBytes + detail::kIndexEntryBytes * room) {
      return Status::corruption("index size " + std::to_string(index.size()) + " does not fit its " +
                                std::to_string(counts[0] + counts[1]) + " entries");
    }
    const uint8_t* p = &index[detail::kIndexFixedBytes];
    for (Section s : kSections) {
      const auto i = static_cast<size_t>(s);
      auto& entries = r.entries_[i];
      entries.resize(static_cast<size_t>(counts[i]));
      for (size_t k = 0; k < entries.size(); ++k, p += detail::kIndexEntryBytes) {
        entries[k] = {detail::get_u64(p), detail::get_u64(p + 8), detail::get_u64(p + 16)};
        const BlockEntry& e = entries[k];
        if (e.offset < detail::kHeaderBytes || e.offset > block_end || e.size > block_end - e.offset) {
          return Status::corruption(block_label(s, static_cast<int64_t>(k), e.offset) + ": " + std::to_string(e.size) +
                                    " bytes run outside the block region [32, " + std::to_string(block_end) + ")");
        }
        if (k > 0 && e.offset < entries[k - 1].offset + entries[k - 1].size) {
          return Status::corruption(block_label(s, static_cast<int64_t>(k), e.offset) +
                                    ": out of order or overlapping block " + std::to_string(k - 1));
        }
        r.section_bytes_[i] += e.size;
        r.max_block_bytes_[i] = std::max(r.max_block_bytes_[i], e.size);
      }
    }
    // Merge the two sections by offset; every block must start where the previous one ended.
    uint64_t cursor = detail::kHeaderBytes;
    std::array<size_t, 2> next{};
    while (next[0] < counts[0] || next[1] < counts[1]) {
      int pick = -1;
      for (int i = 0; i < 2; ++i) {
        if (next[i] >= counts[i]) continue;
        const BlockEntry& e = r.entries_[i][next[i]];
        if (e.offset == cursor && (pick < 0 || e.size == 0)) pick = i;
      }
      if (pick < 0) {
        for (int i = 0; i < 2; ++i) {
          if (next[i] >= counts[i]) continue;
          const uint64_t off = r.entries_[i][next[i]].offset;
          return Status::corruption(
              block_label(static_cast<Section>(i), static_cast<int64_t>(next[i]), off) +
              (off < cursor ? ": overlaps another block" : ": does not follow the previous block") +
              " (expected byte " + std::to_string(cursor) + ")");
        }
      }
      cursor += r.entries_[pick][next[pick]++].size;
    }
    if (cursor != block_end) {
      return Status::corruption("the blocks end at byte " + std::to_string(cursor) + ", the metadata starts at byte " +
                                std::to_string(block_end));
    }
    return Status::ok();
  }

  std::shared_ptr<RandomAccessFile> file_;
  std::vector<std::vector<uint8_t>> scratch_;  // views into it stay valid while open() runs
};

Result<std::unique_ptr<ContainerReader>> ContainerReader::open(std::shared_ptr<RandomAccessFile> file) {
  return ContainerOpener(std::move(file)).open();
}

Result<std::unique_ptr<ContainerReader>> ContainerReader::open(const std::string& path) {
  CSPZ_ASSIGN_OR_RETURN(auto file, PosixFile::open(path));
  return open(std::shared_ptr<RandomAccessFile>(std::move(file)));
}

Status ContainerReader::read_block(Section s, int64_t block, uint8_t* scratch, std::span<const uint8_t>* bytes) const {
  const BlockTiling& t = tiling(s);
  if (block < 0 || block >= t.block_count()) {
    return Status::invalid_argument(file_->name() + ": " + section_name(s) + " block " + std::to_string(block) +
                                    " does not exist (" + std::to_string(t.block_count()) + " blocks)");
  }
  if (!stores_blocks(s)) {
    *bytes = {};
    return Status::ok();
  }
  const BlockEntry& e = entry(s, block);
  CSPZ_RETURN_IF_ERROR(file_->read(e.offset, static_cast<size_t>(e.size), bytes, scratch));
  const uint64_t sum = detail::checksum(*bytes);
  if (sum != e.checksum) {
    return Status::corruption(file_->name() + ": " + block_label(s, block, e.offset) + ": checksum mismatch (stored " +
                              hex(e.checksum) + ", computed " + hex(sum) + ")");
  }
  return Status::ok();
}

Status ContainerReader::verify() const {
  for (Section s : kSections) {
    if (!stores_blocks(s)) continue;
    std::vector<uint8_t> scratch(file_->reads_in_place() ? 0 : static_cast<size_t>(max_block_bytes(s)));
    for (int64_t b = 0; b < tiling(s).block_count(); ++b) {
      std::span<const uint8_t> bytes;
      CSPZ_RETURN_IF_ERROR(read_block(s, b, scratch.data(), &bytes));
    }
  }
  return Status::ok();
}

}  // namespace cspz
