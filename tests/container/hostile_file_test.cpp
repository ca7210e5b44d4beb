// Hostile files: sound files whose metadata, index or blocks were rewritten and every checksum
// recomputed (container_patch.h), as a user who means harm would. Each class is refused with its
// own message, before the reader sizes anything from the rewritten metadata (doc/format.md,
// "Limits"), by the library, the C API and the command line (an error and exit 1 or 2, never a
// crash).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/run_tool.h"
#include "../reader/dct_test_file.h"
#include "../reader/test_space.h"
#include "container_patch.h"
#include "cspz/cspz.h"
#include "cspz/reader.h"
#include "cspz/robot.h"
#include "temp_dir.h"

namespace cspz {
namespace {

using nlohmann::json;
using testing::ContainerParts;

constexpr size_t kField = 0, kMask = 1;

// A sound rank-3 file: the DCT field codec and the lossless mask codec, several blocks each.
std::vector<uint8_t> dct_file() {
  SampledSpace s = test::irregular_space({{-90, 90, 7}, {-60, 60, 6}, {0, 45, 5}});
  test::make_smooth(&s);
  return test::pack_dct(s, {4, 3, 5}, {3});
}

// The same space with the raw codecs.
std::vector<uint8_t> raw_file() {
  return test::pack(test::irregular_space({{-90, 90, 7}, {-60, 60, 6}, {0, 45, 5}}), {4, 3, 5}, {3, 3, 3});
}

// `good` taken apart, edited by `edit` (the parts, and the metadata as JSON), joined and sealed.
template <typename Edit>
std::vector<uint8_t> rewritten(const std::vector<uint8_t>& good, Edit&& edit) {
  ContainerParts p = testing::split(good).value();
  json m = json::parse(p.metadata);
  edit(p, m);
  p.metadata = m.dump();
  return testing::join(p);
}

json axes(int rank, int64_t samples) {
  json a = json::array();
  for (int i = 0; i < rank; ++i) a.push_back({{"min_deg", -90.0}, {"max_deg", 90.0}, {"samples", samples}});
  return a;
}

// The grid becomes `rank` axes of `samples`, each section's block edge `field_edge` and
// `mask_edge` on every axis, and no section stores a block.
std::vector<uint8_t> regridded(const std::vector<uint8_t>& good, int rank, int64_t samples, int64_t field_edge,
                               int64_t mask_edge) {
  return rewritten(good, [&](ContainerParts& p, json& m) {
    p.blocks = {};
    m["grid"]["axes"] = axes(rank, samples);
    m["sections"]["field"]["block_edge"] = std::vector<int64_t>(static_cast<size_t>(rank), field_edge);
    m["sections"]["mask"]["block_edge"] = std::vector<int64_t>(static_cast<size_t>(rank), mask_edge);
  });
}

// The mask section becomes the analytic mask of an inchworm of `robot` (no blocks).
void make_analytic(ContainerParts& p, json& m, const json& robot) {
  p.blocks[kMask].clear();
  p.codec_ids[kMask] = 5;
  m["sections"]["mask"]["codec"] = "mask-analytic";
  m["sections"]["mask"]["codec_id"] = 5;
  m["sections"]["mask"]["params"] = {{"scheme", "analytic"}, {"codec_version", 1}};
  m["robot"] = robot;
}

Status open_status(const std::vector<uint8_t>& bytes) {
  return ContainerReader::open(MemoryFile::borrowing(bytes, "hostile.cspz")).status();
}

Status reader_status(const std::vector<uint8_t>& bytes, const ReaderOptions& options = {}) {
  return Reader::open_memory(bytes, options, "hostile.cspz").status();
}

void expect_status(const Status& st, StatusCode code, const std::string& words) {
  EXPECT_EQ(st.code(), code) << st.to_string();
  EXPECT_NE(st.message().find(words), std::string::npos) << st.message();
}

class HostileFile : public ::testing::Test {
 protected:
  void SetUp() override { install_robot_models(); }

  std::string write(const std::vector<uint8_t>& bytes) {
    const std::string path = dir_.file("hostile.cspz");
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return path;
  }
  // Runs `cspz <command> FILE <rest...>` on the bytes; expects exit `code` and `words` on stderr.
  void expect_tool(const std::vector<uint8_t>& bytes, const std::string& command, std::vector<std::string> rest,
                   int code, const std::string& words) {
    std::vector<std::string> args{command, write(bytes)};
    args.insert(args.end(), rest.begin(), rest.end());
    const testing::ToolRun run = testing::run_tool(args);
    EXPECT_EQ(run.exit_code, code) << command << ": " << run.err;
    EXPECT_NE(run.err.find(words), std::string::npos) << command << ": " << run.err;
  }
  std::string out(const std::string& name) const { return dir_.file(name); }

  testing::TempDir dir_;
};

TEST_F(HostileFile, TheRewritingKeepsASoundFileSound) {
  // The control: split and join alone change nothing a reader sees.
  for (const auto& good : {dct_file(), raw_file()}) {
    const auto same = rewritten(good, [](ContainerParts&, json&) {});
    const SampledSpace want = decode_space(*ContainerReader::open(MemoryFile::borrowing(good)).value()).value();
    auto r = ContainerReader::open(MemoryFile::borrowing(same));
    ASSERT_TRUE(r.is_ok()) << r.status().to_string();
    ASSERT_TRUE((*r)->verify().is_ok());
    const SampledSpace got = decode_space(**r).value();
    EXPECT_EQ(got.field, want.field);
    EXPECT_EQ(got.forbidden, want.forbidden);
    EXPECT_TRUE(Reader::open_memory(same).is_ok());
  }
}

TEST_F(HostileFile, ResealingAllChecksumsGetsAChangedByteToTheDecoder) {
  // The fuzz mutator's resealing: a changed block byte fails its checksum until resealed, then
  // passes every checksum; a file too damaged to take apart is left as it was.
  const std::vector<uint8_t> good = dct_file();
  std::vector<uint8_t> b = good;
  b[40] ^= 0x5a;
  auto r = ContainerReader::open(MemoryFile::borrowing(b));
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ((*r)->verify().code(), StatusCode::kCorruption);
  testing::reseal_all(b);
  r = ContainerReader::open(MemoryFile::borrowing(b));
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_TRUE((*r)->verify().is_ok());
  EXPECT_FALSE(testing::split(std::vector<uint8_t>(good.begin(), good.begin() + 95)).has_value());
  std::vector<uint8_t> short_file(good.begin(), good.begin() + 95);
  testing::reseal_all(short_file);
  EXPECT_EQ(short_file, std::vector<uint8_t>(good.begin(), good.begin() + 95));
}

TEST_F(HostileFile, TooManyVoxelsAreRefusedAtOpen) {
  const auto good = dct_file();
  // The files: 6 x 1,000 and 8 x 200 samples, with empty sections.
  expect_status(open_status(regridded(good, 6, 1000, 100, 100)), StatusCode::kUnsupported,
                "the grid has 1000000000000000000 voxels, more than the 1099511627776");
  const auto eight = regridded(good, 8, 200, 100, 100);
  expect_status(open_status(eight), StatusCode::kUnsupported, "the grid has 2560000000000000000 voxels");
  expect_status(reader_status(eight), StatusCode::kUnsupported, "hostile.cspz: the grid has");
  expect_tool(eight, "info", {}, 2, "voxels, more than the 1099511627776 this cspz reads");
  expect_tool(eight, "decompress", {"-o", out("back.h5")}, 2, "voxels, more than");
  expect_tool(eight, "decompress", {"-o", out("back.npy")}, 2, "voxels, more than");
  expect_tool(eight, "verify", {}, 1, "voxels, more than");
  expect_tool(eight, "query", {"--at", "0,0,0,0,0,0,0,0"}, 2, "voxels, more than");
}

TEST_F(HostileFile, TooManyBlocksAreRefusedAtOpen) {
  // 10^8 voxels (within the grid limit) in blocks of one voxel: 10^8 field blocks.
  const auto file = regridded(dct_file(), 8, 10, 1, 10);
  expect_status(open_status(file), StatusCode::kUnsupported,
                "field section has 100000000 blocks, more than the 67108864");
  expect_status(open_status(regridded(dct_file(), 8, 10, 10, 1)), StatusCode::kUnsupported,
                "mask section has 100000000 blocks");
  // A tiled mask's tiles are the blocks of its cache: 2^28 voxels in 256 blocks of 2^19 tiles.
  const auto tiles = rewritten(dct_file(), [](ContainerParts& p, json& m) {
    m["grid"]["axes"] = axes(1, int64_t{1} << 28);
    m["sections"]["field"]["block_edge"] = {1024};
    m["sections"]["mask"]["block_edge"] = {int64_t{1} << 20};
    m["sections"]["mask"]["params"]["rank"] = 1;
    m["sections"]["mask"]["params"]["tile"] = {2};
    p.blocks[kField].assign(size_t{1} << 18, {});
    p.blocks[kMask].assign(256, {});
  });
  auto container = ContainerReader::open(MemoryFile::borrowing(tiles, "hostile.cspz")).value();
  expect_status(make_mask_decoder(*container).status(), StatusCode::kUnsupported,
                "the mask's tiling of tiles has 134217728 blocks, more than the 67108864");
  expect_status(reader_status(tiles), StatusCode::kUnsupported, "the mask's tiling of tiles has 134217728 blocks");
}

TEST_F(HostileFile, BlocksLargerThanTheLimitsAreRefusedAtOpen) {
  const auto good = dct_file();
  // 40^6 voxels: one field block of 4.1e9 voxels, more than 2^31.
  expect_status(open_status(regridded(good, 6, 40, 40, 4)), StatusCode::kUnsupported,
                "field section's largest block has 4096000000 voxels, more than the 2147483648");
  expect_status(open_status(regridded(good, 6, 40, 4, 40)), StatusCode::kUnsupported,
                "mask section's largest block has 4096000000 voxels");
  // 33^6 voxels in one block: under 2^31 voxels, but 5.2 GB decoded as float32.
  const auto wide = regridded(good, 6, 33, 33, 3);
  expect_status(open_status(wide), StatusCode::kUnsupported,
                "field section's largest block has 5165871876 bytes decoded, more than the 4294967296");
  expect_tool(wide, "verify", {}, 1, "bytes decoded, more than");
  // A DCT block of edge 2^20: within the container's limits, but its transform matrix would
  // take 2^40 entries.
  const auto long_edge = rewritten(good, [](ContainerParts& p, json& m) {
    m["grid"]["axes"] = axes(1, int64_t{1} << 20);
    m["sections"]["field"]["block_edge"] = {int64_t{1} << 20};
    m["sections"]["mask"]["block_edge"] = {int64_t{1} << 20};
    m["sections"]["mask"]["params"]["rank"] = 1;
    m["sections"]["mask"]["params"]["tile"] = {2};
    p.blocks[kField].assign(1, {});
    p.blocks[kMask].assign(1, {});
  });
  ASSERT_TRUE(open_status(long_edge).is_ok());
  expect_status(reader_status(long_edge), StatusCode::kUnsupported,
                "dct field section: block edge 1048576 on axis 1 is more than the 1024 a DCT block may span");
  expect_tool(long_edge, "verify", {}, 1, "is more than the 1024 a DCT block may span");
}

TEST_F(HostileFile, ABlockLongerThanItsCodecDeclaresIsRefusedWhenRead) {
  // Field block 0 holds 4 x 4 x 3 x 5 = 240 bytes of raw voxels; the hostile one 4 more.
  const auto longer = rewritten(raw_file(), [](ContainerParts& p, json&) { p.blocks[kField][0].resize(244, 0); });
  auto container = ContainerReader::open(MemoryFile::borrowing(longer, "hostile.cspz")).value();
  EXPECT_TRUE(container->verify().is_ok()) << "every checksum was recomputed";
  expect_status(decode_space(*container).status(), StatusCode::kCorruption, "field block 0: 244 bytes, raw needs 240");
  auto r = Reader::open_memory(longer, {}, "hostile.cspz").value();
  float v = 0;
  expect_status(r->value_at(Coord{}, &v), StatusCode::kCorruption, "field block 0: 244 bytes, raw needs 240");
  expect_tool(longer, "verify", {}, 1, "field block 0: 244 bytes, raw needs 240");
  // A block the index says runs past the block region is refused at open.
  const auto past = testing::with_entry(raw_file(), 0, 32, uint64_t{1} << 40);
  expect_status(open_status(past), StatusCode::kCorruption, "bytes run outside the block region");
}

TEST_F(HostileFile, ASectionThatMustHoldBlocksButHoldsNoneIsCorrupt) {
  // The file: a dct field section with no blocks verified and answered 0.0 everywhere.
  const auto no_field = rewritten(dct_file(), [](ContainerParts& p, json&) { p.blocks[kField].clear(); });
  const std::string words = "field codec 'dct' (id 2): the section holds no blocks, the codec needs every one";
  EXPECT_TRUE(open_status(no_field).is_ok()) << "the container does not know codecs: info describes it";
  expect_status(reader_status(no_field), StatusCode::kCorruption, words);
  expect_status(decode_space(*ContainerReader::open(MemoryFile::borrowing(no_field)).value()).status(),
                StatusCode::kCorruption, words);
  expect_tool(no_field, "verify", {}, 1, words);
  expect_tool(no_field, "query", {"--at", "0,0,0"}, 2, words);
  const auto no_mask = rewritten(dct_file(), [](ContainerParts& p, json&) { p.blocks[kMask].clear(); });
  expect_status(reader_status(no_mask), StatusCode::kCorruption,
                "mask codec 'mask-lossless' (id 2): the section holds no blocks");
  const auto no_raw = rewritten(raw_file(), [](ContainerParts& p, json&) { p.blocks[kField].clear(); });
  expect_status(reader_status(no_raw), StatusCode::kCorruption, "field codec 'raw' (id 1): the section holds no");
  // And the other way: an analytic mask stores no blocks.
  const auto analytic_with_blocks = rewritten(raw_file(), [](ContainerParts& p, json& m) {
    auto blocks = p.blocks[kMask];
    make_analytic(p, m, {{"model", "inchworm"}, {"links", 3}});
    p.blocks[kMask] = blocks;
  });
  expect_status(reader_status(analytic_with_blocks), StatusCode::kCorruption,
                "mask codec 'mask-analytic' (id 5): the section holds blocks, the codec stores none");
}

TEST_F(HostileFile, ARobotOfTheWrongShapeIsRefused) {
  const auto with_robot = [](const json& robot) {
    return rewritten(raw_file(), [&](ContainerParts& p, json& m) { make_analytic(p, m, robot); });
  };
  // The control: an inchworm of 3 links on the 3-axis grid computes its mask.
  const std::vector<uint8_t> control = with_robot({{"model", "inchworm"}, {"links", 3}});
  auto r = Reader::open_memory(control).value();
  bool free = false;
  EXPECT_TRUE(r->is_free_at(Coord{}, &free).is_ok());

  // Not an object: refused by the container, for any codec.
  for (const json& robot : {json::array({1, 2}), json("inchworm"), json(3)}) {
    const auto file = rewritten(raw_file(), [&](ContainerParts&, json& m) { m["robot"] = robot; });
    expect_status(open_status(file), StatusCode::kCorruption, "metadata robot is not an object or null");
  }
  // An object of the wrong shape: refused when the analytic mask builds its model.
  expect_status(reader_status(with_robot({{"model", "inchworm"}, {"links", "three"}})), StatusCode::kInvalidArgument,
                "\"links\"");
  expect_status(reader_status(with_robot({{"model", "inchworm"}, {"links", 4}})), StatusCode::kInvalidArgument,
                "the robot has 4 joints but the grid 3 axes");
  expect_status(reader_status(with_robot({{"model", "snake"}})), StatusCode::kInvalidArgument,
                "unknown robot model \"snake\"");
  expect_status(reader_status(with_robot({{"links", 3}})), StatusCode::kInvalidArgument,
                "robot JSON: missing \"model\"");
  expect_tool(with_robot({{"model", "inchworm"}, {"links", 4}}), "query", {"--at", "0,0,0"}, 2,
              "the robot has 4 joints but the grid 3 axes");
}

// 10^8 voxels in one DCT field block (its 0-byte payload decodes) and one analytic mask block
// of 100 MB decoded: within the format's limits, but not within a cache budget of 1 MiB.
std::vector<uint8_t> one_huge_block() {
  return rewritten(dct_file(), [](ContainerParts& p, json& m) {
    make_analytic(p, m, {{"model", "inchworm"}, {"links", 8}});
    m["grid"]["axes"] = axes(8, 10);
    m["sections"]["field"]["block_edge"] = std::vector<int64_t>(8, 10);
    m["sections"]["mask"]["block_edge"] = std::vector<int64_t>(8, 10);
    p.blocks[kField] = {{}};
  });
}

TEST_F(HostileFile, ABlockBeyondTheCacheBudgetIsRefusedBeforeAllocating) {
  const auto file = one_huge_block();
  ASSERT_TRUE(open_status(file).is_ok());
  const std::string words = "more than ReaderOptions::cache_bytes (1048576); open with a budget of at least";
  expect_status(reader_status(file, {.cache_bytes = size_t{1} << 20}), StatusCode::kInvalidArgument, words);
  // The C API: the work size asks nothing for a file it cannot open, and open says why.
  size_t need = 0;
  cspz_error error;
  ASSERT_EQ(cspz_work_size(file.data(), file.size(), size_t{1} << 20, &need, &error), CSPZ_OK) << error.message;
  alignas(64) static uint8_t work[1 << 16];
  ASSERT_LE(need, sizeof work);
  cspz_reader* reader = nullptr;
  EXPECT_EQ(cspz_open(file.data(), file.size(), size_t{1} << 20, work, need, &reader, &error), CSPZ_INVALID_ARGUMENT);
  EXPECT_EQ(reader, nullptr);
  EXPECT_NE(std::string(error.message).find("open with a budget of at least"), std::string::npos) << error.message;
  expect_tool(file, "query", {"--at", "0,0,0,0,0,0,0,0", "--cache-bytes", "1048576"}, 2,
              "more than --cache-bytes (1048576)");
}

TEST_F(HostileFile, AWholeDecodeBeyondItsLimitIsRefused) {
  // 17^8 = 7.0e9 voxels, in 256 blocks a section: a reader reads it by region, a whole decode
  // would need 35 GB.
  const auto file = rewritten(dct_file(), [](ContainerParts& p, json& m) {
    make_analytic(p, m, {{"model", "inchworm"}, {"links", 8}});
    m["grid"]["axes"] = axes(8, 17);
    m["sections"]["field"]["block_edge"] = std::vector<int64_t>(8, 9);
    m["sections"]["mask"]["block_edge"] = std::vector<int64_t>(8, 9);
    p.blocks[kField].assign(256, {});
  });
  auto container = ContainerReader::open(MemoryFile::borrowing(file, "hostile.cspz")).value();
  expect_status(decode_space(*container).status(), StatusCode::kUnsupported,
                "the whole space of 6975757441 voxels is more than the 4294967296 a whole decode holds");
  expect_tool(file, "decompress", {"-o", out("back.npy")}, 2, "a whole decode holds in memory; read it by region");
}

TEST_F(HostileFile, ARegionOutsideTheGridIsRefusedBeforeItsArraysAreSized) {
  const std::vector<uint8_t> file = raw_file();
  auto r = Reader::open_memory(file).value();
  IndexBox box;
  for (int a = 0; a < 3; ++a) box.hi[a] = int64_t{1} << 40;  // 2^120 voxels: no array holds them
  Region region;
  expect_status(r->region(box, &region), StatusCode::kInvalidArgument, "box axis 1 [0, 1099511627776) is empty or");
  EXPECT_TRUE(region.field.empty());
  EXPECT_TRUE(region.forbidden.empty());
}

}  // namespace
}  // namespace cspz
