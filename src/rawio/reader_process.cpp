#include "rawio/reader_process.h"

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

#include "io/temp_file.h"

// Present when a sanitizer runtime is linked: it replaces the runtime's last words (a fuzzer's,
// which would record the child's input as its own crash) so that the child just ends.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace cspz::detail {

namespace {

// The exit status of a child whose sanitizer found a fault, or that caught an exception.
constexpr int kFaultExit = 70;

// The request: the box's lo and hi over kMaxRank axes.
using Request = std::array<int64_t, 2 * kMaxRank>;

// The values of a request travel through memory both processes map: the field's float32 first,
// then the mask's bytes at kMaskOffset.
constexpr size_t kMaskOffset = Hdf5ReaderProcess::kMaxRequestVoxels * sizeof(float);
constexpr size_t kSharedBytes = kMaskOffset + Hdf5ReaderProcess::kMaxRequestVoxels;

// ---- The child's side: blocking writes and reads on its end of the socket.

bool send_all(int fd, const void* data, size_t n) {
  const auto* p = static_cast<const uint8_t*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

bool read_all(int fd, void* out, size_t n) {
  auto* p = static_cast<uint8_t*>(out);
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

// A reply is built whole, then sent.
class Reply {
 public:
  template <typename T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof v);
  }
  void put_string(const std::string& s) {
    put(static_cast<uint64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  void put_status(const Status& st) {
    put(static_cast<uint8_t>(st.code()));
    put_string(st.message());
  }
  bool send(int fd) const { return send_all(fd, bytes_.data(), bytes_.size()); }

 private:
  std::vector<uint8_t> bytes_;
};

// Opens the file, sends the header, then answers requests until the parent closes its end (as it
// does when it ends, however it ends). Each step runs under an alarm of `alarm_seconds`: should
// the parent be gone while libhdf5 hangs, the child still ends.
void serve_requests(const std::string& path, int fd, uint8_t* shared, unsigned alarm_seconds) {
  ::alarm(alarm_seconds);
  auto raw = Hdf5RawFile::open(path);
  ::alarm(0);
  Reply header;
  header.put_status(raw.status());
  if (raw.is_ok()) {
    const RawHeader& h = (*raw)->header();
    header.put(static_cast<uint32_t>(h.axes.size()));
    for (const Axis& a : h.axes) {
      header.put(a.min_deg);
      header.put(a.max_deg);
      header.put(a.samples);
    }
    header.put_string(h.info.name);
    header.put_string(h.info.unit);
    header.put_string(h.robot_json);
    header.put(static_cast<uint8_t>(h.info.defined_at_forbidden));
    header.put(static_cast<uint8_t>(h.has_mask));
  }
  if (!header.send(fd) || !raw.is_ok()) return;
  const bool has_mask = (*raw)->header().has_mask;
  Request request;
  while (read_all(fd, request.data(), sizeof request)) {
    IndexBox box;
    std::copy_n(request.begin(), kMaxRank, box.lo.begin());
    std::copy_n(request.begin() + kMaxRank, kMaxRank, box.hi.begin());
    Reply status;
    ::alarm(alarm_seconds);
    status.put_status(
        (*raw)->read_box(box, reinterpret_cast<float*>(shared), has_mask ? shared + kMaskOffset : nullptr));
    ::alarm(0);
    if (!status.send(fd)) return;
  }
}

[[noreturn]] void child_main(const std::string& path, int fd, uint8_t* shared, double step_seconds) {
  // No PR_SET_PDEATHSIG: it fires when the thread that forked ends, which a reader may outlive.
  ::signal(SIGALRM, SIG_DFL);
  if (&__sanitizer_set_death_callback != nullptr) __sanitizer_set_death_callback([] { ::_exit(kFaultExit); });
  // _exit, never exit: the parent's atexit handlers and buffers are the parent's.
  try {
    serve_requests(path, fd, shared, static_cast<unsigned>(std::ceil(step_seconds)) + 1);
  } catch (...) {
    ::_exit(kFaultExit);
  }
  ::_exit(0);
}

std::string how_it_ended(int wait_status) {
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    return "was ended by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  if (WIFEXITED(wait_status)) return "exited with status " + std::to_string(WEXITSTATUS(wait_status));
  return "ended";
}

}  // namespace

Hdf5ReaderProcess::Hdf5ReaderProcess(pid_t pid, int fd, uint8_t* shared, double step_seconds)
    : pid_(pid), fd_(fd), shared_(shared), step_seconds_(step_seconds) {}

Hdf5ReaderProcess::~Hdf5ReaderProcess() {
  if (pid_ > 0) (void)stop(/*kill=*/true, "");
}

Result<std::unique_ptr<Hdf5ReaderProcess>> Hdf5ReaderProcess::start(const std::string& path, double step_seconds) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno_status(path, errno);
  void* shared = ::mmap(nullptr, kSharedBytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) return errno_status("cannot start the HDF5 reader process: mmap", errno);
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    const int err = errno;
    ::munmap(shared, kSharedBytes);
    return errno_status("cannot start the HDF5 reader process: socketpair", err);
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    ::munmap(shared, kSharedBytes);
    return errno_status("cannot start the HDF5 reader process: fork", err);
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(path, fds[1], static_cast<uint8_t*>(shared), step_seconds);
  }
  ::close(fds[1]);
  std::unique_ptr<Hdf5ReaderProcess> p(new Hdf5ReaderProcess(pid, fds[0], static_cast<uint8_t*>(shared), step_seconds));
  // Nothing the file says is longer than the file (the default strings are short).
  CSPZ_RETURN_IF_ERROR(p->receive_header(std::max<uint64_t>(static_cast<uint64_t>(st.st_size), 64)));
  return p;
}

Hdf5ReaderProcess::Deadline Hdf5ReaderProcess::next_deadline() const {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(step_seconds_));
}

Status Hdf5ReaderProcess::stop(bool kill, const std::string& why) {
  if (pid_ <= 0) return Status::invalid_argument("the HDF5 reader process has ended after an earlier error");
  ::close(fd_);
  fd_ = -1;
  ::munmap(shared_, kSharedBytes);
  shared_ = nullptr;
  if (kill) ::kill(pid_, SIGKILL);
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  pid_ = -1;
  if (!why.empty()) return Status::invalid_argument(why);
  // The host may reap children itself (SIGCHLD ignored): then how it ended is unknown.
  return Status::invalid_argument("libhdf5 failed on this file: its reader process " +
                                  (r > 0 ? how_it_ended(status) : std::string("ended")));
}

Status Hdf5ReaderProcess::receive(void* out, size_t n, Deadline deadline) {
  auto* p = static_cast<uint8_t*>(out);
  while (n > 0) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", step_seconds_);
      return stop(/*kill=*/true, std::string("libhdf5 took more than ") + seconds +
                                     " s over one step of reading this file; it is refused as damaged "
                                     "(or its disk is too slow)");
    }
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(std::min<int64_t>(left.count(), 1 << 30)));
    if (ready < 0 && errno != EINTR) return stop(/*kill=*/true, "cannot wait for the HDF5 reader process");
    if (ready <= 0) continue;
    const ssize_t k = ::read(fd_, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return stop(/*kill=*/false, "");
    p += k;
    n -= static_cast<size_t>(k);
  }
  return Status::ok();
}

Status Hdf5ReaderProcess::receive_status(Deadline deadline) {
  uint8_t code = 0;
  CSPZ_RETURN_IF_ERROR(receive(&code, 1, deadline));
  // An error message is short; a longer one means the child's memory is damaged.
  CSPZ_ASSIGN_OR_RETURN(std::string message, receive_string(1 << 16, deadline));
  if (code > static_cast<uint8_t>(StatusCode::kInternal))
    return stop(/*kill=*/true, "the HDF5 reader process sent a status it does not have");
  if (code == static_cast<uint8_t>(StatusCode::kOk)) return Status::ok();
  return Status(static_cast<StatusCode>(code), std::move(message));
}

Result<std::string> Hdf5ReaderProcess::receive_string(uint64_t limit, Deadline deadline) {
  uint64_t n = 0;
  CSPZ_RETURN_IF_ERROR(receive(&n, sizeof n, deadline));
  if (n > limit) return stop(/*kill=*/true, "the HDF5 reader process sent a string longer than the file");
  std::string s(static_cast<size_t>(n), '\0');
  CSPZ_RETURN_IF_ERROR(receive(s.data(), s.size(), deadline));
  return s;
}

Status Hdf5ReaderProcess::receive_header(uint64_t string_limit) {
  const Deadline deadline = next_deadline();
  CSPZ_RETURN_IF_ERROR(receive_status(deadline));
  uint32_t rank = 0;
  CSPZ_RETURN_IF_ERROR(receive(&rank, sizeof rank, deadline));
  if (rank < 1 || rank > kMaxRank) return stop(/*kill=*/true, "the HDF5 reader process sent a header of no grid");
  header_.axes.resize(rank);
  for (Axis& a : header_.axes) {
    CSPZ_RETURN_IF_ERROR(receive(&a.min_deg, sizeof a.min_deg, deadline));
    CSPZ_RETURN_IF_ERROR(receive(&a.max_deg, sizeof a.max_deg, deadline));
    CSPZ_RETURN_IF_ERROR(receive(&a.samples, sizeof a.samples, deadline));
  }
  CSPZ_ASSIGN_OR_RETURN(header_.info.name, receive_string(string_limit, deadline));
  CSPZ_ASSIGN_OR_RETURN(header_.info.unit, receive_string(string_limit, deadline));
  CSPZ_ASSIGN_OR_RETURN(header_.robot_json, receive_string(string_limit, deadline));
  uint8_t flags[2] = {};
  CSPZ_RETURN_IF_ERROR(receive(flags, sizeof flags, deadline));
  header_.info.defined_at_forbidden = flags[0] != 0;
  header_.has_mask = flags[1] != 0;
  rank_ = static_cast<int>(rank);
  return Status::ok();
}

Status Hdf5ReaderProcess::read_request(const IndexBox& box, float* field, uint8_t* forbidden) {
  if (pid_ <= 0) return stop(false, "");
  Request request{};
  std::copy_n(box.lo.begin(), kMaxRank, request.begin());
  std::copy_n(box.hi.begin(), kMaxRank, request.begin() + kMaxRank);
  const Deadline deadline = next_deadline();
  if (!send_all(fd_, request.data(), sizeof request)) return stop(/*kill=*/false, "");
  CSPZ_RETURN_IF_ERROR(receive_status(deadline));
  const auto n = static_cast<size_t>(box.voxels(rank_));
  std::memcpy(field, shared_, n * sizeof(float));
  if (header_.has_mask) std::memcpy(forbidden, shared_ + kMaskOffset, n);
  return Status::ok();
}

Status Hdf5ReaderProcess::read_box(const IndexBox& box, float* field, uint8_t* forbidden) {
  // Requests are boxes that are contiguous in the C order over `box`: whole along the axes after
  // a split axis s, one index along the axes before it, and runs of at most kMaxRequestVoxels.
  int s = rank_ - 1;
  int64_t inner = 1;  // the voxels of one index along s
  while (s > 0 && inner * (box.hi[s] - box.lo[s]) <= kMaxRequestVoxels) inner *= box.hi[s] - box.lo[s], --s;
  const int64_t run = std::clamp<int64_t>(kMaxRequestVoxels / inner, 1, box.hi[s] - box.lo[s]);
  IndexBox piece = box;
  Coord at = box.lo;
  size_t offset = 0;
  do {
    for (int a = 0; a < s; ++a) piece.lo[a] = at[a], piece.hi[a] = at[a] + 1;
    for (int64_t j = box.lo[s]; j < box.hi[s]; j += run) {
      piece.lo[s] = j;
      piece.hi[s] = std::min(j + run, box.hi[s]);
      CSPZ_RETURN_IF_ERROR(read_request(piece, field + offset, header_.has_mask ? forbidden + offset : nullptr));
      offset += static_cast<size_t>(piece.voxels(rank_));
    }
  } while (next_coord(s, box.lo, box.hi, at) >= 0);
  return Status::ok();
}

}  // namespace cspz::detail
