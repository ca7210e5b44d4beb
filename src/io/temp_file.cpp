#include "io/temp_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <vector>

namespace cspz::detail {

namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The process's umask, read once (umask() can only be read by setting it).
mode_t process_umask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

}  // namespace

Status errno_status(const std::string& what, int err) {
  const std::string m = what + ": " + std::strerror(err);
  return err == ENOENT ? Status::not_found(m) : Status::io_error(m);
}

Status check_output_path(const std::string& path) {
  if (path.empty() || path.back() == '/') return Status::invalid_argument("output path '" + path + "' names no file");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return Status::invalid_argument(path + ": is a directory");
  }
  const std::string folder = folder_of(path);
  if (::stat(folder.c_str(), &st) != 0) return errno_status(path + ": folder " + folder, errno);
  if (!S_ISDIR(st.st_mode)) return Status::invalid_argument(path + ": " + folder + " is not a directory");
  return Status::ok();
}

Result<std::string> create_temp_beside(const std::string& path, int* fd) {
  CSPZ_RETURN_IF_ERROR(check_output_path(path));
  std::string templ = folder_of(path) + "/." + base_of(path) + ".tmp-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const int f = ::mkstemp(buf.data());
  if (f < 0) return errno_status("cannot create a temporary file beside " + path, errno);
  ::fchmod(f, 0666 & ~process_umask());  // mkstemp makes 0600; an output file gets the usual mode
  if (fd) {
    *fd = f;
  } else {
    ::close(f);
  }
  return std::string(buf.data());
}

Status publish_temp(const std::string& temp_path, const std::string& path) {
  const int f = ::open(temp_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f < 0) return errno_status("cannot reopen " + temp_path, errno);
  const int rc = ::fsync(f);
  const int err = errno;
  ::close(f);
  if (rc != 0) return errno_status("fsync " + temp_path, err);
  if (::rename(temp_path.c_str(), path.c_str()) != 0) return errno_status("cannot rename into " + path, errno);
  const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {  // the rename is done; a folder that refuses fsync only weakens durability
    ::fsync(dir);
    ::close(dir);
  }
  return Status::ok();
}

}  // namespace cspz::detail
