// libhdf5 runs in a child process (src/rawio/reader_process.h): a file that crashes or hangs
// libhdf5 when read in process gives the caller an error, and reads that span many requests give
// what one in-process read gives.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "../container/temp_dir.h"
#include "cspz/raw_io.h"
#include "rawio/hdf5_raw_file.h"
#include "rawio/reader_process.h"

namespace cspz {
namespace {

using testing::TempDir;
using Clock = std::chrono::steady_clock;

const std::string kCorpus = std::string(CSPZ_SOURCE_DIR) + "/tests/fuzz/corpus/hdf5/";

// How libhdf5 fares on `path` in a process of its own, without cspz's child: opened in process
// and, when it opens, the box of at most 2 voxels per axis read, as the fuzz target does.
// Returns the wait status, or nothing when the process still runs after `seconds` (then killed).
std::optional<int> read_in_process(const std::string& path, double seconds) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    auto raw = detail::Hdf5RawFile::open(path);
    if (raw.is_ok()) {
      IndexBox box;
      for (size_t a = 0; a < (*raw)->header().axes.size(); ++a)
        box.hi[a] = std::min<int64_t>((*raw)->header().axes[a].samples, 2);
      std::vector<float> field(1 << 8);
      std::vector<uint8_t> forbidden(1 << 8);
      (void)(*raw)->read_box(box, field.data(), forbidden.data());
    }
    ::_exit(0);
  }
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (Clock::now() < end) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    ::usleep(10000);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return std::nullopt;
}

Status open_and_read(const std::string& path, const RawReadOptions& options = {}) {
  CSPZ_ASSIGN_OR_RETURN(auto reader, RawReader::open(path, options));
  IndexBox box;
  for (int a = 0; a < reader->grid().rank(); ++a) box.hi[a] = std::min<int64_t>(reader->grid().shape()[a], 2);
  const auto n = static_cast<size_t>(box.voxels(reader->grid().rank()));
  std::vector<float> field(n);
  std::vector<uint8_t> forbidden(n);
  return reader->read_box(box, field, forbidden);
}

TEST(RawReaderProcess, AFileThatCrashesLibhdf5InProcessIsAnError) {
  const std::string path = kCorpus + "libhdf5_segv.h5";
  const std::optional<int> alone = read_in_process(path, 30);
  ASSERT_TRUE(alone.has_value()) << "libhdf5 hung on the file instead of failing";
  // A signal, or a sanitizer's exit after its report: the in-process read does not survive.
  ASSERT_FALSE(WIFEXITED(*alone) && WEXITSTATUS(*alone) == 0)
      << "libhdf5 now reads " << path << " without failing; choose another fixture";
  const Status st = open_and_read(path);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << st.to_string();
  EXPECT_NE(st.message().find(path + ": libhdf5 failed on this file: its reader process "), std::string::npos)
      << st.message();
}

TEST(RawReaderProcess, AFileThatHangsLibhdf5IsRefusedAfterTheStepTime) {
  const std::string path = kCorpus + "libhdf5_hang.h5";
  ASSERT_FALSE(read_in_process(path, 3).has_value()) << "libhdf5 no longer hangs on " << path;
  const auto t0 = Clock::now();
  const Status st = open_and_read(path, {.step_seconds = 0.5});
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << st.to_string();
  EXPECT_NE(st.message().find("libhdf5 took more than 0.5 s over one step of reading this file"), std::string::npos)
      << st.message();
  EXPECT_LT(seconds, 2.5);
}

TEST(RawReaderProcess, StepTimeMustBeInRange) {
  for (const double bad : {0.0, -1.0, std::nan(""), 2e6, std::numeric_limits<double>::infinity()}) {
    const Status st = open_and_read(kCorpus + "raw.h5", {.step_seconds = bad});
    EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(st.message().find("step_seconds must be in (0, 1e6]"), std::string::npos) << st.message();
  }
  EXPECT_TRUE(open_and_read(kCorpus + "raw.h5", {.step_seconds = 1e6}).is_ok());
}

// The child outlives the thread that opened its reader: reads from another thread still work.
TEST(RawReaderProcess, AReaderOutlivesTheThreadThatOpenedIt) {
  std::unique_ptr<RawReader> reader;
  std::thread([&] { reader = RawReader::open(kCorpus + "raw.h5").value(); }).join();
  ::usleep(100000);
  const Grid& g = reader->grid();
  std::vector<float> field(static_cast<size_t>(g.size()));
  std::vector<uint8_t> forbidden(field.size());
  const Status st = reader->read_box(g.whole(), field, forbidden);
  EXPECT_TRUE(st.is_ok()) << st.to_string();
}

// Boxes of more than Hdf5ReaderProcess::kMaxRequestVoxels are read in several requests, split
// on different axes; every voxel equals its closed form.
TEST(RawReaderProcess, BoxesOfManyRequestsReadEveryVoxel) {
  TempDir dir;
  for (const std::vector<Axis>& axes : {std::vector<Axis>{{-90, 90, 2}, {-90, 90, 2100}, {-90, 90, 2100}},
                                        std::vector<Axis>{{-90, 90, 3}, {-90, 90, 1100}, {-90, 90, 1300}}}) {
    SampledSpace s;
    s.grid = Grid::make(axes).value();
    ASSERT_GT(s.grid.size(), detail::Hdf5ReaderProcess::kMaxRequestVoxels);
    for (int64_t i = 0; i < s.grid.size(); ++i) {
      s.field.push_back(static_cast<float>(i % 8191) * 0.25f);
      s.forbidden.push_back(static_cast<uint8_t>(i % 5 == 0));
    }
    const std::string path = dir.file("big.h5");
    ASSERT_TRUE(write_raw(path, s).is_ok());
    auto whole = read_raw(path);
    ASSERT_TRUE(whole.is_ok()) << whole.status().to_string();
    EXPECT_EQ(whole->field, s.field);
    EXPECT_EQ(whole->forbidden, s.forbidden);
    // A box off the origin on every axis.
    auto reader = RawReader::open(path).value();
    IndexBox box;
    box.lo = {1, 7, 5};
    box.hi = {s.grid.shape()[0], s.grid.shape()[1] - 3, s.grid.shape()[2]};
    const auto n = static_cast<size_t>(box.voxels(3));
    std::vector<float> field(n);
    std::vector<uint8_t> forbidden(n);
    ASSERT_TRUE(reader->read_box(box, field, forbidden).is_ok());
    size_t k = 0, wrong = 0;
    Coord c = box.lo;
    do {
      const int64_t i = s.grid.flat_index(c);
      wrong += field[k] != s.field[static_cast<size_t>(i)] || forbidden[k] != s.forbidden[static_cast<size_t>(i)];
      ++k;
    } while (next_coord(3, box.lo, box.hi, c) >= 0);
    EXPECT_EQ(k, n);
    EXPECT_EQ(wrong, 0u);
  }
}

}  // namespace
}  // namespace cspz
