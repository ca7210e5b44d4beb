// The committed golden files: they read back to their closed-form spaces, this build still
// writes them byte for byte, `cspz info --json` still says what the committed .info.json says
// (and what the space implies), and every committed bad file is still rejected.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../cli/run_tool.h"
#include "../container/temp_dir.h"
#include "cspz/box_decoder.h"
#include "cspz/container.h"
#include "golden_spaces.h"

namespace cspz {
namespace {

std::string golden_path(const std::string& name) { return std::string(CSPZ_SOURCE_DIR) + "/tests/golden/" + name; }

TEST(Golden, FilesDecodeToTheirSpacesAndAreStillWrittenTheSame) {
  for (const int rank : golden::kRanks) {
    const std::string path = golden_path("rank" + std::to_string(rank) + ".cspz");
    const auto committed = testing::read_file_bytes(path);
    ASSERT_FALSE(committed.empty()) << path;
    EXPECT_EQ(committed, golden::golden_container(rank))
        << "the writer's output changed for rank " << rank
        << ": a format change needs a new version and new golden files";
    auto r = ContainerReader::open(path);
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    ASSERT_TRUE(r.value()->verify().is_ok());
    const SampledSpace want = golden::golden_space(rank);
    const SampledSpace got = decode_space(*r.value()).value();
    EXPECT_EQ(got.grid, want.grid);
    EXPECT_EQ(got.field, want.field);
    EXPECT_EQ(got.forbidden, want.forbidden);
  }
}

TEST(Golden, InfoJsonMatchesTheCommittedOutputAndTheSpace) {
  for (const int rank : golden::kRanks) {
    const std::string base = "rank" + std::to_string(rank);
    const auto run = testing::run_tool({"info", golden_path(base + ".cspz"), "--json"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto got = nlohmann::json::parse(run.out);
    const auto committed = testing::read_file_bytes(golden_path(base + ".info.json"));
    EXPECT_EQ(got, nlohmann::json::parse(committed.begin(), committed.end())) << run.out;

    // the same figures from the space itself
    const SampledSpace s = golden::golden_space(rank);
    EXPECT_EQ(got["rank"], rank);
    for (int a = 0; a < rank; ++a) {
      EXPECT_EQ(got["axes"][a]["samples"], s.grid.axis(a).samples);
      EXPECT_EQ(got["axes"][a]["min_deg"], s.grid.axis(a).min_deg);
      EXPECT_EQ(got["axes"][a]["max_deg"], s.grid.axis(a).max_deg);
    }
    EXPECT_EQ(got["field_codec"], "raw");
    EXPECT_EQ(got["mask_codec"], "raw");
    EXPECT_EQ(got["field_bytes"], 4 * s.grid.size());
    const BlockTiling mask_tiling = BlockTiling::make(s.grid, std::vector<int64_t>{rank == 3 ? 3 : 2}).value();
    int64_t mask_bytes = 0;
    for (int64_t b = 0; b < mask_tiling.block_count(); ++b) mask_bytes += (mask_tiling.block_voxels(b) + 7) / 8;
    EXPECT_EQ(got["mask_bytes"], mask_bytes);
    const auto size = static_cast<int64_t>(testing::read_file_bytes(golden_path(base + ".cspz")).size());
    EXPECT_EQ(got["total_bytes"], size);
    EXPECT_DOUBLE_EQ(got["ratio_f32"].get<double>(),
                     4.0 * static_cast<double>(s.grid.size()) / static_cast<double>(size));
    EXPECT_DOUBLE_EQ(got["forbidden_fraction"].get<double>(), s.forbidden_fraction());
  }
}

TEST(Golden, BadFilesAreRejected) {
  for (const auto& bad : golden::bad_files()) {
    const std::string path = golden_path("bad/" + bad.name + ".cspz");
    EXPECT_EQ(testing::read_file_bytes(path), bad.bytes) << path;
    const auto run = testing::run_tool({"verify", path});
    EXPECT_EQ(run.exit_code, 1) << bad.name << ": " << run.err;
    EXPECT_NE(run.err.find(bad.words), std::string::npos) << bad.name << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;  // one line
  }
}

}  // namespace
}  // namespace cspz
