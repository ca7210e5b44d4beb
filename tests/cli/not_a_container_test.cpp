// `cspz info` and `cspz verify` given something other than a container: a raw space (HDF5 or
// .npy) is named as such with the command that makes a container of it; a directory and an
// empty file are named too. Each is one line on stderr, nothing on stdout, exit 2 (verify: 1
// for an empty file, as for its other bad files).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../container/temp_dir.h"
#include "cspz/raw_io.h"
#include "run_tool.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::TempDir;

SampledSpace small_space() {
  SampledSpace s;
  s.grid = Grid::make({{-90, 90, 4}, {-90, 90, 3}}).value();
  s.info = {"tau1", "N m"};
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    s.field.push_back(static_cast<float>(i));
    s.forbidden.push_back(static_cast<uint8_t>(i % 5 == 0));
  }
  return s;
}

void expect_one_line(const testing::ToolRun& run, const std::vector<std::string>& words, int exit_code = 2) {
  EXPECT_EQ(run.exit_code, exit_code) << run.err;
  for (const std::string& w : words)
    EXPECT_NE(run.err.find(w), std::string::npos) << "missing '" << w << "' in " << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST(NotAContainer, RawSpacesAreNamedWithTheCommandThatMakesAContainer) {
  TempDir dir;
  const std::string h5 = dir.file("space.h5"), npy = dir.file("space.npy");
  ASSERT_TRUE(write_raw(h5, small_space()).is_ok());
  ASSERT_TRUE(write_npy(npy, small_space()).is_ok());
  for (const std::string command : {"info", "verify"}) {
    SCOPED_TRACE(command);
    expect_one_line(run_tool({command, h5}), {"cspz " + command + ": ", h5 + " is an HDF5 file, not a cspz container",
                                              "cspz compress " + h5 + " -o OUT.cspz", "cspz pack " + h5});
    expect_one_line(run_tool({command, npy}), {npy + " is a .npy array, not a cspz container", "cspz compress " + npy});
  }
  // The advice works: the packed file is a container.
  ASSERT_EQ(run_tool({"pack", h5, "-o", dir.file("packed.cspz")}).exit_code, 0);
  EXPECT_EQ(run_tool({"info", dir.file("packed.cspz")}).exit_code, 0);
  EXPECT_EQ(run_tool({"verify", dir.file("packed.cspz")}).exit_code, 0);
}

TEST(NotAContainer, DirectoriesAndEmptyFilesAreNamed) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("folder.cspz"));
  testing::write_file_bytes(dir.file("empty.cspz"), {});
  for (const std::string command : {"info", "verify"}) {
    SCOPED_TRACE(command);
    expect_one_line(run_tool({command, dir.file("folder.cspz")}), {"folder.cspz is a directory, not a cspz container"});
    // verify: a file that is there but not sound exits 1 (tests/golden's bad files).
    expect_one_line(run_tool({command, dir.file("empty.cspz")}),
                    {"empty.cspz is an empty file (0 bytes), not a cspz container"}, command == "verify" ? 1 : 2);
  }
}

TEST(NotAContainer, OtherBadBytesKeepTheReadersMessage) {
  TempDir dir;
  testing::write_file_bytes(dir.file("text.cspz"), std::vector<uint8_t>(200, 'x'));
  const auto info = run_tool({"info", dir.file("text.cspz")});
  EXPECT_EQ(info.exit_code, 2);
  EXPECT_NE(info.err.find("wrong magic"), std::string::npos) << info.err;
  const auto verify = run_tool({"verify", dir.file("text.cspz")});
  EXPECT_EQ(verify.exit_code, 1);  // verify: a file that is there but not sound
  EXPECT_NE(verify.err.find("wrong magic"), std::string::npos) << verify.err;
}

}  // namespace
}  // namespace cspz
