// Hostile files: sound files whose metadata, index or blocks were rewritten and every checksum
// recomputed (container_patch.h), as a user who means harm would. Each class is refused with its
// own message, by the library and the command line (an error and exit 1 or 2, never a crash).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli/run_tool.h"
#include "../reader/dct_test_file.h"
#include "../reader/test_space.h"
#include "container_patch.h"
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
  ContainerParts p = testing::split(good);
  json m = json::parse(p.metadata);
  edit(p, m);
  p.metadata = m.dump();
  return testing::join(p);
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

Status reader_status(const std::vector<uint8_t>& bytes) {
  return Reader::open_memory(bytes, {}, "hostile.cspz").status();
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
  auto r = Reader::open_memory(with_robot({{"model", "inchworm"}, {"links", 3}})).value();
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
                "robot JSON needs a \"model\" string");
  expect_tool(with_robot({{"model", "inchworm"}, {"links", 4}}), "query", {"--at", "0,0,0"}, 2,
              "the robot has 4 joints but the grid 3 axes");
}

}  // namespace
}  // namespace cspz
