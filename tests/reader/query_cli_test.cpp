// `cspz query` end to end: its JSON against the reader's own answers, and its errors.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "../cli/run_tool.h"
#include "../container/temp_dir.h"
#include "cspz/reader.h"
#include "test_space.h"

namespace cspz {
namespace {

using testing::run_tool;
using testing::split_words;
using testing::ToolRun;

ToolRun run(const std::string& args) { return run_tool(split_words(args)); }

class QueryCli : public ::testing::Test {
 protected:
  void SetUp() override {
    space_ = test::irregular_space({{-90, 90, 7}, {-60, 60, 5}, {0, 45, 4}});
    bytes_ = test::pack(space_, {3, 2, 4}, {2, 5, 3});
    dir_ = std::make_unique<testing::TempDir>();
    path_ = dir_->file("query_cli.cspz");
    std::ofstream(path_, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes_.data()), static_cast<std::streamsize>(bytes_.size()));
  }
  std::unique_ptr<testing::TempDir> dir_;  // made in SetUp, once the test is known
  SampledSpace space_;
  std::vector<uint8_t> bytes_;
  std::string path_;
};

TEST_F(QueryCli, JsonListsEachConfigurationInOrder) {
  const std::vector<std::vector<double>> qs = {{-90, -60, 0}, {31.5, -7, 12}, {90, 60, 45}, {3, 2, 1}};
  const std::string points = dir_->file("points.txt");
  std::ofstream(points) << "# one configuration a line\n90 60 45\n\n3,2,1  # trailing comment\n";
  for (const char* interp : {"nearest", "linear"}) {
    const ToolRun r =
        run("query " + path_ + " --at -90,-60,0 --at=31.5,-7,12 --points " + points + " --json --interp " + interp);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json list = nlohmann::json::parse(r.out);
    ASSERT_EQ(list.size(), qs.size());
    auto reader = Reader::open_memory(bytes_).value();
    const Interpolation how = std::string(interp) == "linear" ? Interpolation::kLinear : Interpolation::kNearest;
    for (size_t i = 0; i < qs.size(); ++i) {
      float want;
      bool free;
      Coord voxel;
      ASSERT_TRUE(reader->value(qs[i], how, &want).is_ok());
      ASSERT_TRUE(reader->is_free(qs[i], &free).is_ok());
      ASSERT_TRUE(reader->voxel(qs[i], &voxel).is_ok());
      EXPECT_EQ(list[i]["at"].get<std::vector<double>>(), qs[i]);
      EXPECT_EQ(static_cast<float>(list[i]["value"].get<double>()), want) << i;  // the float reads back exactly
      EXPECT_EQ(list[i]["free"].get<bool>(), free);
      EXPECT_EQ(list[i]["voxel"].get<std::vector<int64_t>>(), std::vector<int64_t>(voxel.begin(), voxel.begin() + 3));
    }
  }
}

TEST_F(QueryCli, TextNamesValueFreenessAndVoxel) {
  const ToolRun r = run("query " + path_ + " --at -90,-60,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string want_free = space_.forbidden[0] ? "forbidden" : "free";
  EXPECT_NE(r.out.find("tau1 = " + std::to_string(0) + " N m  " + want_free + "  voxel [0, 0, 0]"), std::string::npos)
      << r.out;
}

TEST_F(QueryCli, BadInputIsAOneLineErrorWithExitTwo) {
  const struct {
    std::string args, words;
  } cases[] = {
      {"query " + path_ + " --at 1,2", "expected 3 angles, got 2"},
      {"query " + path_ + " --at 1,nan,3", "angle 2 is NaN"},
      {"query " + path_ + " --at 1,x,3", "'x' is not an angle"},
      {"query " + path_ + " --at 100,0,0", "outside"},
      {"query " + path_, "give configurations"},
      {"query " + path_ + " --points /no/such/file", "cannot open"},
      {"query " + std::string(CSPZ_SOURCE_DIR) + " --at 1,2,3", "directory"},
      {"query " + path_ + " --at 1,2,3 --interp cubic", "cubic"},
  };
  for (const auto& c : cases) {
    const ToolRun r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  const ToolRun clamped = run("query " + path_ + " --at 100,0,0 --clamp");
  EXPECT_EQ(clamped.exit_code, 0) << clamped.err;
  EXPECT_NE(clamped.out.find("voxel [6, 2, 0]"), std::string::npos) << clamped.out;
}

}  // namespace
}  // namespace cspz
