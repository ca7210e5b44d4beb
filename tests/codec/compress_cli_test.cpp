// `cspz compress` from the command line: a small inchworm compressed, decompressed by
// `cspz decompress`, and bad parameters refused with exit status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "../cli/run_tool.h"
#include "../container/temp_dir.h"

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

// info --json names each section's codec version and a tiled mask's tile and cell edges.
TEST(CompressCli, InfoNamesCodecVersionsAndMaskTiles) {
  cspz::testing::TempDir dir;
  const std::string raw = dir.file("tiles.h5"), map = dir.file("tiles.cspz");
  ASSERT_EQ(run("sample --robot inchworm --dof 3 --samples 9 -o " + raw), 0);
  ASSERT_EQ(run("compress " + raw + " --field-codec dct --max-error 1e-3 --mask-tile 4,3,9 -o " + map), 0);
  const auto info = cspz::testing::run_tool({"info", map, "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["field_codec_version"], 2);
  EXPECT_EQ(j["mask_codec_version"], 6);
  EXPECT_EQ(j["mask_tile_edge"], nlohmann::json::array({4, 3, 9}));
  // Cells: 2 on an even tile edge, the tile edge's smallest divisor (3) on an odd one, 2 where
  // the tile spans the axis.
  EXPECT_EQ(j["mask_cell_edge"], nlohmann::json::array({2, 3, 2}));
}

// --field-codec: tt reports its ranks in compress --json and in info --json; auto (the default)
// picks one of the two and says which; tt with --threshold or --block names the flags.
TEST(CompressCli, FieldCodecFlag) {
  const std::string base = "compress --robot inchworm --dof 3 --samples 9 --max-error 1e-3 --json -o ";
  const std::string tt = temp_path("tt.cspz"), automatic = temp_path("auto.cspz"), dct = temp_path("dct.cspz");
  const auto t = cspz::testing::run_tool(cspz::testing::split_words(base + tt + " --field-codec tt"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto tj = nlohmann::json::parse(t.out);
  EXPECT_EQ(tj["field_codec"], "tt");
  ASSERT_EQ(tj["field_ranks"].size(), 2u);
  const auto info = cspz::testing::run_tool({"info", tt, "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["field_ranks"], tj["field_ranks"]);
  EXPECT_EQ(run("verify " + tt), 0);

  const auto d = cspz::testing::run_tool(cspz::testing::split_words(base + dct + " --field-codec dct"));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_FALSE(nlohmann::json::parse(d.out).contains("field_ranks"));
  const auto a = cspz::testing::run_tool(cspz::testing::split_words(base + automatic));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto aj = nlohmann::json::parse(a.out);
  const int64_t smaller =
      std::min(tj["field_bytes"].get<int64_t>(), nlohmann::json::parse(d.out)["field_bytes"].get<int64_t>());
  EXPECT_EQ(aj["field_bytes"].get<int64_t>(), smaller);

  const auto th = cspz::testing::run_tool(cspz::testing::split_words(
      "compress --robot inchworm --dof 3 --samples 9 --threshold 1 --field-codec tt -o " + tt));
  EXPECT_EQ(th.exit_code, 2);
  EXPECT_NE(th.err.find("--threshold"), std::string::npos) << th.err;
  EXPECT_NE(th.err.find("--field-codec"), std::string::npos) << th.err;
  const auto bl = cspz::testing::run_tool(cspz::testing::split_words(base + tt + " --field-codec tt --block 4"));
  EXPECT_EQ(bl.exit_code, 2);
  EXPECT_NE(bl.err.find("--block"), std::string::npos) << bl.err;
  EXPECT_EQ(run(base + tt + " --field-codec zfp"), 2);
  for (const auto& f : {tt, automatic, dct}) std::filesystem::remove(f);
}

// --mask-block applies with --robot (the analytic mask's tiling): info --json reads it back.
TEST(CompressCli, MaskBlockAppliesWithRobot) {
  const std::string out = temp_path("mask_block.cspz");
  const std::string base = "compress --robot inchworm --dof 3 --samples 9 --max-error 1e-3 -o " + out;
  for (const auto& [flag, edge] : {std::pair<std::string, std::vector<int64_t>>{" --mask-block 3", {3, 3, 3}},
                                   {" --mask-block 2,4,9", {2, 4, 9}},
                                   {"", {9, 9, 9}}}) {  // the default: 9^3 voxels are one block
    const auto c = cspz::testing::run_tool(cspz::testing::split_words(base + flag));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const auto info = cspz::testing::run_tool({"info", out, "--json"});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_EQ(j["mask_codec"], "mask-analytic") << flag;
    EXPECT_EQ(j["mask_block_edge"].get<std::vector<int64_t>>(), edge) << flag;
  }
  const auto bad = cspz::testing::run_tool(cspz::testing::split_words(base + " --mask-block 0"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--mask-block"), std::string::npos) << bad.err;
  std::filesystem::remove(out);
}

// The analytic mask of --robot is never compared with a sampled mask: its errors print as
// "not measured" and null; a lossless mask's are measured (0).
TEST(CompressCli, MaskErrorsNotMeasuredSaySo) {
  const std::string map = temp_path("errors.cspz"), raw = temp_path("errors.h5");
  const std::string robot = "compress --robot inchworm --dof 3 --samples 9 --max-error 1e-3 -o " + map;
  const auto text = cspz::testing::run_tool(cspz::testing::split_words(robot));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("mask errors not measured"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("free space lost"), std::string::npos) << text.out;
  const auto json = cspz::testing::run_tool(cspz::testing::split_words(robot + " --json"));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_TRUE(j.at("mask_false_free").is_null()) << json.out;
  EXPECT_TRUE(j.at("mask_false_forbidden").is_null()) << json.out;

  ASSERT_EQ(run("sample --robot inchworm --dof 3 --samples 9 -o " + raw), 0);
  const std::string file = "compress " + raw + " --max-error 1e-3 -o " + map;
  const auto lossless_text = cspz::testing::run_tool(cspz::testing::split_words(file));
  ASSERT_EQ(lossless_text.exit_code, 0) << lossless_text.err;
  EXPECT_NE(lossless_text.out.find("free space lost 0, forbidden called free 0"), std::string::npos)
      << lossless_text.out;
  const auto lossless = cspz::testing::run_tool(cspz::testing::split_words(file + " --json"));
  ASSERT_EQ(lossless.exit_code, 0) << lossless.err;
  const auto l = nlohmann::json::parse(lossless.out);
  EXPECT_EQ(l.at("mask"), "mask-lossless");
  EXPECT_EQ(l.at("mask_false_free"), 0.0);
  EXPECT_EQ(l.at("mask_false_forbidden"), 0.0);
  for (const auto& f : {map, raw}) std::filesystem::remove(f);
}

}  // namespace
