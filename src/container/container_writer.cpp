#include <vector>

#include "container/format.h"
#include "cspz/container.h"
#include "io/little_endian.h"

namespace cspz {

ContainerWriter::ContainerWriter(std::unique_ptr<AppendFile> out) : out_(std::move(out)) {}

Result<std::unique_ptr<ContainerWriter>> ContainerWriter::create(std::unique_ptr<AppendFile> out) {
  const auto header = detail::encode_header(kFormatVersion);
  CSPZ_RETURN_IF_ERROR(out->append(header));
  return std::make_unique<ContainerWriter>(std::move(out));
}

Result<std::unique_ptr<ContainerWriter>> ContainerWriter::create(const std::string& path) {
  CSPZ_ASSIGN_OR_RETURN(auto file, AtomicFileWriter::create(path));
  return create(std::unique_ptr<AppendFile>(std::move(file)));
}

Status ContainerWriter::append_block(Section s, int64_t block, std::span<const uint8_t> bytes) {
  if (committed_) return Status::internal("append_block after commit");
  auto& entries = entries_[static_cast<size_t>(s)];
  if (block != static_cast<int64_t>(entries.size())) {
    return Status::internal(std::string(section_name(s)) + " block " + std::to_string(block) +
                            " appended out of order (expected block " + std::to_string(entries.size()) + ")");
  }
  entries.push_back({out_->size(), bytes.size(), detail::checksum(bytes)});
  return out_->append(bytes);
}

Status ContainerWriter::commit(const ContainerMetadata& metadata) {
  if (committed_) return Status::internal("commit twice");
  for (Section s : kSections) {
    const SectionLayout& l = metadata.section(s);
    if (l.codec_id == 0 || l.codec.empty()) {
      return Status::internal(std::string(section_name(s)) + " section has no codec");
    }
    CSPZ_ASSIGN_OR_RETURN(const BlockTiling tiling, metadata.tiling(s));
    const auto n = static_cast<int64_t>(entries_[static_cast<size_t>(s)].size());
    if (n != 0 && n != tiling.block_count()) {
      return Status::internal(std::string(section_name(s)) + " section holds " + std::to_string(n) + " of " +
                              std::to_string(tiling.block_count()) + " blocks");
    }
  }
  ContainerMetadata m = metadata;
  if (m.tool_version.empty()) m.tool_version = CSPZ_VERSION;
  CSPZ_ASSIGN_OR_RETURN(const std::string text, m.to_json());
  const std::span<const uint8_t> meta_bytes(reinterpret_cast<const uint8_t*>(text.data()), text.size());

  detail::Footer footer;
  footer.metadata_offset = out_->size();
  footer.metadata_size = meta_bytes.size();
  footer.metadata_checksum = detail::checksum(meta_bytes);
  CSPZ_RETURN_IF_ERROR(out_->append(meta_bytes));

  const size_t entry_count = entries_[0].size() + entries_[1].size();
  std::vector<uint8_t> index(detail::kIndexFixedBytes + detail::kIndexEntryBytes * entry_count, 0);
  detail::put_u32(&index[0], static_cast<uint32_t>(detail::kSectionCount));
  uint8_t* p = &index[detail::kIndexPreambleBytes];
  for (Section s : kSections) {
    detail::put_u32(p, m.section(s).codec_id);
    detail::put_u64(p + 8, entries_[static_cast<size_t>(s)].size());
    p += detail::kSectionRowBytes;
  }
  for (const auto& entries : entries_) {
    for (const BlockEntry& e : entries) {
      detail::put_u64(p, e.offset);
      detail::put_u64(p + 8, e.size);
      detail::put_u64(p + 16, e.checksum);
      p += detail::kIndexEntryBytes;
    }
  }
  footer.index_offset = out_->size();
  footer.index_size = index.size();
  footer.index_checksum = detail::checksum(index);
  CSPZ_RETURN_IF_ERROR(out_->append(index));
  CSPZ_RETURN_IF_ERROR(out_->append(detail::encode_footer(footer)));
  CSPZ_RETURN_IF_ERROR(out_->commit());
  committed_ = true;
  return Status::ok();
}

}  // namespace cspz
