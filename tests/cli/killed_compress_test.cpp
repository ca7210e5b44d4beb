// kill -9 during `cspz compress` leaves the target path as it was: the tool writes a temporary
// file beside it and renames it into place only when the file is complete (src/io/temp_file.h).
// A killed run cannot remove its temporary file; that is left as ".<name>.tmp-XXXXXX".
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../container/temp_dir.h"
#include "../robot/test_scale.h"
#include "run_tool.h"

namespace cspz {
namespace {

// Starts the tool with `args`, its output thrown away; returns its pid.
pid_t start_tool(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(CSPZ_TOOL));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(CSPZ_TOOL, argv.data());
    ::_exit(127);
  }
  return pid;
}

int temp_files_in(const std::string& folder) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    n += e.path().filename().string().find(".tmp-") != std::string::npos;
  }
  return n;
}

TEST(KilledCompress, LeavesTheTargetAsItWas) {
  testing::TempDir dir;
  const std::string raw = dir.file("raw.h5"), out = dir.file("out.cspz");
  ASSERT_EQ(testing::run_tool({"sample", "--robot", "inchworm", "--dof", "5", "-o", raw}).exit_code, 0);
  const std::vector<uint8_t> before{'o', 'l', 'd'};
  testing::write_file_bytes(out, before);
  const std::vector<std::string> args = {"compress", raw, "-o", out, "--threads", "1"};

  int killed_while_writing = 0;
  // Under the sanitizers (CSPZ_TEST_SCALE=small) the tool runs slower: fewer, spread moments.
  const std::vector<int> moments =
      test::small_scale() ? std::vector<int>{100, 700, 1500} : std::vector<int>{50, 200, 400, 700, 1000, 1300};
  for (const int ms : moments) {
    const pid_t pid = start_tool(args);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    ::kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const std::vector<uint8_t> now = testing::read_file_bytes(out);
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(now, before) << "killed after " << ms << " ms";
      killed_while_writing += temp_files_in(dir.file("")) > 0;
    } else {
      // It finished first: the target is then the complete file.
      EXPECT_EQ(WEXITSTATUS(status), 0);
      EXPECT_EQ(testing::run_tool({"verify", out}).exit_code, 0);
      testing::write_file_bytes(out, before);
    }
  }
  EXPECT_GT(killed_while_writing, 0) << "no kill landed while the temporary file was open";
  // A run that is not killed replaces the target.
  ASSERT_EQ(testing::run_tool(args).exit_code, 0);
  EXPECT_EQ(testing::run_tool({"verify", out}).exit_code, 0);
}

}  // namespace
}  // namespace cspz
