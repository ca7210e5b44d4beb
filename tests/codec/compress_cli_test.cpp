// `cspz compress` from the command line: a small inchworm compressed, decompressed by
// `cspz decompress`, and bad parameters refused with exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

int run(const std::string& args) {
  const std::string cmd = std::string(CSPZ_TOOL) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cspz_compress_cli_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(CompressCli, CompressesAndDecompressesASampledInchworm) {
  const std::string out = temp_path("a.cspz");
  ASSERT_EQ(run("compress --robot inchworm --dof 3 --samples 9 --max-error 1e-3 --block 4 -o " + out), 0);
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_EQ(run("verify " + out), 0);
  std::filesystem::remove(out);
}

TEST(CompressCli, BadParametersExitWithStatus2) {
  const std::string out = temp_path("bad.cspz");
  const std::string base = "compress --robot inchworm --dof 3 --samples 9 -o " + out + " ";
  EXPECT_EQ(run(base + "--max-error 0"), 2);
  EXPECT_EQ(run(base + "--max-error -1e-3"), 2);
  EXPECT_EQ(run(base + "--block 0"), 2);
  EXPECT_EQ(run(base + "--block 10"), 2);
  EXPECT_EQ(run(base + "--fill nothing"), 2);
  EXPECT_EQ(run(base + "--max-error 1e-3 --rmse 1e-3"), 2);
  EXPECT_EQ(run(base + "--target-bytes 10"), 2);  // target bytes need a raw file in memory
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
