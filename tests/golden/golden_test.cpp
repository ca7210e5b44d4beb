// The committed golden files: they read back to their closed-form spaces, this build still
// writes them byte for byte, `cspz info --json` still says what the committed .info.json says
// (and what the space implies), and every committed bad file is still rejected.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "../cli/run_tool.h"
#include "../container/container_patch.h"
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

nlohmann::json committed_checksums() {
  const auto text = testing::read_file_bytes(golden_path("codecs/decoded.json"));
  return nlohmann::json::parse(text.begin(), text.end());
}

// Each codec version's committed file: its sections name that codec and version, it decodes to
// its committed checksums, its field meets its bound against the space it was made from and its
// mask is that space's (or, conservative, calls no forbidden voxel free), and this build still
// writes it byte for byte (unless it is an older version it only reads).
TEST(Golden, CodecFilesDecodeAsCommittedAndAreStillWrittenTheSame) {
  const nlohmann::json checksums = committed_checksums();
  for (const golden::CodedGolden& g : golden::coded_goldens()) {
    SCOPED_TRACE(g.name);
    const auto committed = testing::read_file_bytes(golden_path("codecs/" + g.name + ".cspz"));
    ASSERT_FALSE(committed.empty());
    auto r = ContainerReader::open(MemoryFile::borrowing(committed));
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    ASSERT_TRUE(r.value()->verify().is_ok());
    const ContainerMetadata& m = r.value()->metadata();
    const auto version = [](const SectionLayout& l) { return nlohmann::json::parse(l.params).at("codec_version"); };
    EXPECT_EQ(m.section(Section::kField).codec, g.field_codec);
    EXPECT_EQ(version(m.section(Section::kField)), g.field_version);
    EXPECT_EQ(m.section(Section::kMask).codec, g.mask_codec);
    EXPECT_EQ(version(m.section(Section::kMask)), g.mask_version);

    const SampledSpace got = decode_space(*r.value()).value();
    EXPECT_EQ(golden::field_checksum(got), checksums.at(g.name).at("field"));
    EXPECT_EQ(golden::mask_checksum(got), checksums.at(g.name).at("mask"));
    double max_err = 0.0, sse = 0.0;
    int64_t free = 0, false_free = 0;
    for (size_t i = 0; i < got.field.size(); ++i) {
      if (g.space.forbidden[i] != 0) {
        false_free += got.forbidden[i] == 0;
        continue;
      }
      const double e = std::abs(static_cast<double>(got.field[i]) - static_cast<double>(g.space.field[i]));
      max_err = std::max(max_err, e);
      sse += e * e;
      ++free;
    }
    EXPECT_LE(g.rmse ? std::sqrt(sse / static_cast<double>(free)) : max_err, g.bound);
    if (g.mask_exact) {
      EXPECT_EQ(got.forbidden, g.space.forbidden);
    }
    if (g.conservative) {
      EXPECT_EQ(false_free, 0);
    }

    if (!g.written) {
      continue;  // an older version, read only
    }
    if (g.bytes.empty()) {
      ADD_FAILURE() << "this build cannot write " << g.name;
    } else {
      EXPECT_EQ(committed, g.bytes) << "the bitstream of " << g.name
                                    << " changed: bump its codec version and add golden files for the new one "
                                       "(tests/golden/make_golden.cpp), keeping this one";
    }
  }
}

// A file of a codec version older than the one a build reads is refused, with the advice to
// compress the space again; one of a newer version is refused as unsupported.
TEST(Golden, OtherCodecVersionsAreRefusedWithAdvice) {
  struct Case {
    std::string file;
    const char* section;
    int version;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"dct2-lossless4", "field", 1, "dct codec version 1 (this cspz reads version 2; compress the space again)"},
      {"dct2-lossless4", "field", 3, "dct codec version 3 (this cspz reads version 2)"},
      {"tt2-conservative3", "field", 1, "tt codec version 1 (this cspz reads version 2; compress the space again)"},
      {"dct2-lossless4", "mask", 2, "compress the space again"},
      {"dct2-lossless6", "mask", 7, "lossless mask codec version 7 is not supported (this build reads 3, 4, 5 and 6)"},
      {"tt2-conservative3", "mask", 2, "compress the space again"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file + " " + c.section + " version " + std::to_string(c.version));
    testing::ContainerParts p =
        testing::split(testing::read_file_bytes(golden_path("codecs/" + c.file + ".cspz"))).value();
    nlohmann::json m = nlohmann::json::parse(p.metadata);
    m["sections"][c.section]["params"]["codec_version"] = c.version;
    p.metadata = m.dump();
    const std::vector<uint8_t> bytes = testing::join(p);
    auto r = ContainerReader::open(MemoryFile::borrowing(bytes));
    const Status st = r.is_ok() ? decode_space(*r.value()).status() : r.status();
    ASSERT_FALSE(st.is_ok());
    EXPECT_NE(st.message().find(c.words), std::string::npos) << st.to_string();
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
