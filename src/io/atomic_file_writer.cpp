#include <unistd.h>
#include <cerrno>

#include "cspz/file.h"
#include "io/temp_file.h"

namespace cspz {

namespace {
constexpr size_t kBufferBytes = size_t{1} << 20;
}

AtomicFileWriter::AtomicFileWriter(std::string path, std::string temp_path, int fd)
    : path_(std::move(path)), temp_path_(std::move(temp_path)), fd_(fd) {
  buffer_.reserve(kBufferBytes);
}

Result<std::unique_ptr<AtomicFileWriter>> AtomicFileWriter::create(const std::string& path) {
  int fd = -1;
  CSPZ_ASSIGN_OR_RETURN(std::string temp, detail::create_temp_beside(path, &fd));
  return std::make_unique<AtomicFileWriter>(path, std::move(temp), fd);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temp_path_.c_str());
}

Status AtomicFileWriter::write_all(std::span<const uint8_t> bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return detail::errno_status("cannot write " + temp_path_, errno);
    }
    done += static_cast<size_t>(w);
  }
  return Status::ok();
}

Status AtomicFileWriter::flush_buffer() {
  CSPZ_RETURN_IF_ERROR(write_all(buffer_));
  buffer_.clear();
  return Status::ok();
}

Status AtomicFileWriter::append(std::span<const uint8_t> bytes) {
  if (fd_ < 0) return Status::internal("append to " + path_ + " after commit");
  size_ += bytes.size();
  if (buffer_.size() + bytes.size() > kBufferBytes) CSPZ_RETURN_IF_ERROR(flush_buffer());
  if (bytes.size() >= kBufferBytes) return write_all(bytes);  // large writes bypass the buffer
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  return Status::ok();
}

Status AtomicFileWriter::commit() {
  if (fd_ < 0) return Status::internal("commit of " + path_ + " twice");
  CSPZ_RETURN_IF_ERROR(flush_buffer());
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) return detail::errno_status("cannot close " + temp_path_, errno);
  CSPZ_RETURN_IF_ERROR(detail::publish_temp(temp_path_, path_));
  committed_ = true;
  return Status::ok();
}

}  // namespace cspz
