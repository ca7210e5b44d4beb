// A child process that reads a raw HDF5 file for its parent. libhdf5 1.10 (Debian 12's) can
// crash, hang or ask for absurd memory on a damaged file (doc/fuzzing.md); in a child, such a
// file ends the child, not the caller, and the caller gets an error. The child opens the file
// when it starts and then reads boxes on request: requests and statuses go over a socket, the
// values through memory both map. The parent checks the values (cspz/raw_io.h).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>

#include "cspz/status.h"
#include "rawio/hdf5_raw_file.h"

namespace cspz::detail {

class Hdf5ReaderProcess {
 public:
  // The most voxels one request reads: the child's buffers and one step's work stay small.
  static constexpr int64_t kMaxRequestVoxels = int64_t{1} << 22;

  // Starts the child on `path` and waits for its header, at most `step_seconds`. A child that
  // dies or overruns the time is an error (kInvalidArgument: the file is refused); so is a
  // header string longer than the file. Messages name no path.
  static Result<std::unique_ptr<Hdf5ReaderProcess>> start(const std::string& path, double step_seconds);
  ~Hdf5ReaderProcess();
  Hdf5ReaderProcess(const Hdf5ReaderProcess&) = delete;
  Hdf5ReaderProcess& operator=(const Hdf5ReaderProcess&) = delete;

  const RawHeader& header() const { return header_; }

  // Reads `box` (C order over the box) in requests of at most kMaxRequestVoxels, each within
  // `step_seconds`; `forbidden` is left alone when the file has no mask. After an error that
  // ended the child, every later call fails. REQUIRES: box inside the grid and non-empty; the
  // arrays hold box.voxels() entries.
  Status read_box(const IndexBox& box, float* field, uint8_t* forbidden);

 private:
  using Deadline = std::chrono::steady_clock::time_point;

  Hdf5ReaderProcess(pid_t pid, int fd, uint8_t* shared, double step_seconds);
  Deadline next_deadline() const;
  Status receive_header(uint64_t string_limit);
  Status read_request(const IndexBox& box, float* field, uint8_t* forbidden);
  // Reads exactly n bytes of the child's reply before `deadline`.
  Status receive(void* out, size_t n, Deadline deadline);
  // The child's status for the request; its message names no path.
  Status receive_status(Deadline deadline);
  Result<std::string> receive_string(uint64_t limit, Deadline deadline);
  // Ends the child (killed when `kill`, else reaped as it ends) and returns the error that says
  // how it went; every later call fails.
  Status stop(bool kill, const std::string& why);

  pid_t pid_ = -1;
  int fd_ = -1;
  uint8_t* shared_ = nullptr;  // a request's values, mapped by both processes
  double step_seconds_;
  RawHeader header_;
  int rank_ = 0;
};

}  // namespace cspz::detail
