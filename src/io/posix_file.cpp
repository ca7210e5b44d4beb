#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>

#include "cspz/file.h"
#include "io/read_range.h"
#include "io/temp_file.h"

namespace cspz {

PosixFile::PosixFile(std::string path, const uint8_t* map, uint64_t size)
    : path_(std::move(path)), map_(map), size_(size) {}

PosixFile::~PosixFile() {
  if (map_) ::munmap(const_cast<uint8_t*>(map_), static_cast<size_t>(size_));
}

Result<std::shared_ptr<PosixFile>> PosixFile::open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return detail::errno_status(path, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return detail::errno_status(path, err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::invalid_argument(path + (S_ISDIR(st.st_mode) ? ": is a directory" : ": is not a regular file"));
  }
  const auto size = static_cast<uint64_t>(st.st_size);
  const uint8_t* map = nullptr;
  if (size > 0) {
    void* m = ::mmap(nullptr, static_cast<size_t>(size), PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      return detail::errno_status("cannot map " + path, err);
    }
    map = static_cast<const uint8_t*>(m);
  }
  ::close(fd);  // the mapping stays valid
  return std::make_shared<PosixFile>(path, map, size);
}

Status PosixFile::read(uint64_t offset, size_t n, std::span<const uint8_t>* result, uint8_t*) const {
  CSPZ_RETURN_IF_ERROR(detail::check_read_range(path_, offset, n, size_));
  *result = n == 0 ? std::span<const uint8_t>() : std::span<const uint8_t>(map_ + offset, n);
  return Status::ok();
}

}  // namespace cspz
