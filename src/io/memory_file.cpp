#include "cspz/file.h"
#include "io/read_range.h"

namespace cspz {

MemoryFile::MemoryFile(std::vector<uint8_t> owned, std::span<const uint8_t> view, std::string name)
    : owned_(std::move(owned)),
      view_(owned_.empty() ? view : std::span<const uint8_t>(owned_)),
      name_(std::move(name)) {}

std::shared_ptr<MemoryFile> MemoryFile::owning(std::vector<uint8_t> bytes, std::string name) {
  return std::make_shared<MemoryFile>(std::move(bytes), std::span<const uint8_t>(), std::move(name));
}

std::shared_ptr<MemoryFile> MemoryFile::borrowing(std::span<const uint8_t> bytes, std::string name) {
  return std::make_shared<MemoryFile>(std::vector<uint8_t>(), bytes, std::move(name));
}

Status MemoryFile::read(uint64_t offset, size_t n, std::span<const uint8_t>* result, uint8_t*) const {
  CSPZ_RETURN_IF_ERROR(detail::check_read_range(name_, offset, n, view_.size()));
  *result = view_.subspan(static_cast<size_t>(offset), n);
  return Status::ok();
}

Status MemoryAppendFile::append(std::span<const uint8_t> bytes) {
  out_->insert(out_->end(), bytes.begin(), bytes.end());
  return Status::ok();
}

}  // namespace cspz
