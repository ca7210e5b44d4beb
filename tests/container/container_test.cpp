// The container: round trips through memory, the layout of doc/format.md checked byte by byte
// with an independent XXH64, and the bad files a reader must reject.
#include "cspz/container.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "container_patch.h"
#include "cspz/box_decoder.h"
#include "cspz/raw_pack.h"

namespace cspz {
namespace {

using testing::le64;
using testing::reseal;
using testing::set_le32;
using testing::set_le64;
using testing::with_entry;
using testing::xxh;

// A rank-3 space, 5 x 4 x 3, with a closed-form field and mask.
SampledSpace small_space() {
  SampledSpace s;
  s.grid = Grid::make({{-20, 20, 5}, {0, 30, 4}, {-10, 10, 3}}).value();
  s.info = {"tau1", "N m"};
  s.robot_json = R"({"links":3})";
  for (int64_t i = 0; i < s.grid.size(); ++i) {
    const Coord c = s.grid.voxel_of(i);
    s.field.push_back(0.5f * static_cast<float>(c[0]) - 2.0f * static_cast<float>(c[1]) +
                      0.125f * static_cast<float>(c[2]));
    s.forbidden.push_back((c[0] + c[1] * c[2]) % 3 == 0 ? 1 : 0);
  }
  return s;
}

std::vector<uint8_t> pack_in_memory(const SampledSpace& s, std::vector<int64_t> field_edge,
                                    std::vector<int64_t> mask_edge) {
  std::vector<uint8_t> bytes;
  auto w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  const RawPackInput in{s.grid, s.info, s.robot_json, std::move(field_edge), std::move(mask_edge), ""};
  EXPECT_TRUE(pack_raw(in, box_source_of(s), *w).is_ok());
  return bytes;
}

Status open_status(const std::vector<uint8_t>& bytes) {
  return ContainerReader::open(MemoryFile::borrowing(bytes, "t.cspz")).status();
}

void expect_rejected(const std::vector<uint8_t>& bytes, StatusCode code, const std::string& words) {
  const Status st = open_status(bytes);
  EXPECT_EQ(st.code(), code) << st.to_string();
  EXPECT_NE(st.message().find(words), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("t.cspz"), std::string::npos) << st.message();
}

TEST(Container, RoundTripOfTheRawCodecs) {
  const SampledSpace s = small_space();
  for (const auto& [fe, me] : {std::pair<std::vector<int64_t>, std::vector<int64_t>>{{2, 2, 2}, {2, 2, 2}},
                               {{5, 4, 3}, {3, 1, 2}},
                               {{1, 1, 1}, {4, 3, 3}}}) {
    const auto bytes = pack_in_memory(s, fe, me);
    auto r = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
    EXPECT_TRUE(r->verify().is_ok());
    EXPECT_EQ(r->metadata().grid, s.grid);
    EXPECT_EQ(r->metadata().info.name, "tau1");
    EXPECT_EQ(nlohmann::json::parse(r->metadata().robot_json), nlohmann::json::parse(s.robot_json));
    EXPECT_DOUBLE_EQ(r->metadata().forbidden_fraction, s.forbidden_fraction());
    EXPECT_EQ(r->metadata().section(Section::kField).block_edge, fe);
    // raw sizes: 4 bytes a voxel; ceil(voxels / 8) a mask block
    EXPECT_EQ(r->section_bytes(Section::kField), 4u * 60u);
    uint64_t mask_bytes = 0;
    for (int64_t b = 0; b < r->tiling(Section::kMask).block_count(); ++b) {
      mask_bytes += static_cast<uint64_t>((r->tiling(Section::kMask).block_voxels(b) + 7) / 8);
    }
    EXPECT_EQ(r->section_bytes(Section::kMask), mask_bytes);
    const SampledSpace back = decode_space(*r).value();
    EXPECT_EQ(back.field, s.field);
    EXPECT_EQ(back.forbidden, s.forbidden);
  }
}

TEST(Container, LayoutMatchesTheSpec) {
  const auto b = pack_in_memory(small_space(), {5, 4, 3}, {5, 4, 3});  // one block a section
  const uint8_t magic[8] = {0x89, 'C', 'S', 'P', 'Z', 0x0D, 0x0A, 0x1A};
  EXPECT_EQ(std::memcmp(b.data(), magic, 8), 0);
  EXPECT_EQ(b[8], 1);  // version
  EXPECT_EQ(le64(b, 24), xxh(b, 0, 24));
  const size_t f = b.size() - 64;
  EXPECT_EQ(std::memcmp(&b[f + 56], "CSPZ-END", 8), 0);
  EXPECT_EQ(le64(b, f + 48), xxh(b, f, 48));
  const uint64_t m = le64(b, f), msize = le64(b, f + 8), i = le64(b, f + 16), isize = le64(b, f + 24);
  EXPECT_EQ(m, 32u + 240u + 8u);  // 60 floats, then 60 bits in 8 bytes
  EXPECT_EQ(m + msize, i);
  EXPECT_EQ(i + isize, f);
  EXPECT_EQ(isize, 40u + 2u * 24u);
  EXPECT_EQ(le64(b, f + 32), xxh(b, m, msize));
  EXPECT_EQ(le64(b, f + 40), xxh(b, i, isize));
  // first entry: the field block at 32, 240 bytes, its checksum; then the mask block
  EXPECT_EQ(le64(b, i + 40), 32u);
  EXPECT_EQ(le64(b, i + 48), 240u);
  EXPECT_EQ(le64(b, i + 56), xxh(b, 32, 240));
  EXPECT_EQ(le64(b, i + 64), 272u);
  EXPECT_EQ(le64(b, i + 72), 8u);
  const auto meta =
      nlohmann::json::parse(std::string(b.begin() + static_cast<long>(m), b.begin() + static_cast<long>(i)));
  EXPECT_EQ(meta["grid"]["axes"][1]["samples"], 4);
  EXPECT_EQ(meta["sections"]["mask"]["codec"], "raw");
  EXPECT_EQ(meta["format_version"], 1);
}

TEST(Container, SectionWithoutBlocksAndInterleaving) {
  const SampledSpace s = small_space();
  ContainerMetadata m;
  m.grid = s.grid;
  m.section(Section::kField) = {"raw", 1, {5, 4, 3}, {}};
  m.section(Section::kMask) = {"analytic", 7, {1, 1, 1}, R"({"robot":"inchworm"})"};
  std::vector<uint8_t> bytes;
  auto w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  const std::vector<uint8_t> block(240, 3);
  ASSERT_TRUE(w->append_block(Section::kField, 0, block).is_ok());
  ASSERT_TRUE(w->commit(m).is_ok());
  auto r = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
  EXPECT_FALSE(r->stores_blocks(Section::kMask));
  EXPECT_EQ(nlohmann::json::parse(r->metadata().section(Section::kMask).params)["robot"], "inchworm");
  EXPECT_TRUE(r->verify().is_ok());
  std::span<const uint8_t> got;
  EXPECT_TRUE(r->read_block(Section::kMask, 5, nullptr, &got).is_ok());
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(r->read_block(Section::kMask, 60, nullptr, &got).is_ok());
  // an unknown codec opens and verifies, but does not decode
  const auto dec = BoxDecoder::make(*r);
  EXPECT_EQ(dec.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(dec.status().message().find("analytic"), std::string::npos) << dec.status().message();

  // interleaved: mask 0, field 0, field 1, mask 1, ... with zero-size blocks between
  ContainerMetadata m2 = m;
  m2.section(Section::kField).block_edge = {3, 4, 3};
  m2.section(Section::kMask) = {"x", 2, {3, 4, 3}, {}};
  bytes.clear();
  w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  ASSERT_TRUE(w->append_block(Section::kMask, 0, {}).is_ok());
  ASSERT_TRUE(w->append_block(Section::kField, 0, block).is_ok());
  ASSERT_TRUE(w->append_block(Section::kField, 1, {}).is_ok());
  ASSERT_TRUE(w->append_block(Section::kMask, 1, std::vector<uint8_t>(7, 9)).is_ok());
  ASSERT_TRUE(w->commit(m2).is_ok());
  r = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
  ASSERT_TRUE(r->read_block(Section::kMask, 1, nullptr, &got).is_ok());
  EXPECT_EQ(std::vector<uint8_t>(got.begin(), got.end()), std::vector<uint8_t>(7, 9));
  EXPECT_EQ(r->entry(Section::kMask, 1).offset, 32u + 240u);
}

TEST(Container, WriterRefusesIncompleteOrDisorderedSections) {
  const SampledSpace s = small_space();
  ContainerMetadata m;
  m.grid = s.grid;
  m.section(Section::kField) = {"raw", 1, {3, 4, 3}, {}};  // 2 blocks
  m.section(Section::kMask) = {"raw", 1, {5, 4, 3}, {}};
  std::vector<uint8_t> bytes;
  auto w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  EXPECT_FALSE(w->append_block(Section::kField, 1, {}).is_ok());
  ASSERT_TRUE(w->append_block(Section::kField, 0, {}).is_ok());
  const Status st = w->commit(m);
  EXPECT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("1 of 2"), std::string::npos) << st.message();
  m.section(Section::kMask).codec_id = 0;
  EXPECT_FALSE(w->commit(m).is_ok());
}

TEST(ContainerRejects, EmptyShortAndWrongMagic) {
  expect_rejected({}, StatusCode::kCorruption, "empty");
  auto b = pack_in_memory(small_space(), {2, 2, 2}, {2, 2, 2});
  expect_rejected(std::vector<uint8_t>(b.begin(), b.begin() + 95), StatusCode::kCorruption, "too short");
  auto wrong = b;
  wrong[1] = 'X';
  expect_rejected(wrong, StatusCode::kCorruption, "magic");
}

TEST(ContainerRejects, FutureVersionAndReservedBits) {
  const auto good = pack_in_memory(small_space(), {2, 2, 2}, {2, 2, 2});
  auto b = good;
  set_le32(b, 8, 2);
  reseal(b);
  expect_rejected(b, StatusCode::kUnsupported, "newer");
  b = good;
  set_le32(b, 8, 0);
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "version 0");
  for (int bit = 0; bit < 32; ++bit) {
    b = good;
    set_le32(b, 12, uint32_t{1} << bit);
    reseal(b);
    expect_rejected(b, StatusCode::kCorruption, "reserved flag");
  }
  b = good;
  b[20] = 1;
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "reserved");
  b = good;
  b[12] = 1;  // not resealed: the flag check still comes first
  expect_rejected(b, StatusCode::kCorruption, "reserved flag");
}

TEST(ContainerRejects, FooterPointingPastTheEndOrOverflowing) {
  const auto good = pack_in_memory(small_space(), {2, 2, 2}, {2, 2, 2});
  const size_t f = good.size() - 64;
  auto b = good;
  set_le64(b, f + 16, good.size() + 100);  // index past the end
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "index");
  b = good;
  set_le64(b, f + 24, UINT64_MAX);  // index size overflowing
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "index");
  b = good;
  set_le64(b, f + 8, UINT64_MAX - 10);  // metadata size overflowing
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "metadata");
  b = good;
  set_le64(b, f, 0);  // metadata inside the header
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "metadata");
  b = good;
  b[f + 3] ^= 1;  // not resealed
  expect_rejected(b, StatusCode::kCorruption, "footer");
}

TEST(ContainerRejects, BadIndexEntries) {
  const auto good = pack_in_memory(small_space(), {3, 4, 3}, {3, 4, 3});  // 2 blocks a section
  // file order: field 0 @32 (144 B), mask 0 @176 (5 B), field 1 @181 (96 B), mask 1 @277 (3 B);
  // index order: the field's entries, then the mask's
  const size_t i = testing::index_offset(good);
  ASSERT_EQ(le64(good, i + 40 + 24 * 0), 32u);
  ASSERT_EQ(le64(good, i + 40 + 24 * 1), 181u);
  ASSERT_EQ(le64(good, i + 40 + 24 * 2), 176u);
  ASSERT_EQ(le64(good, i + 40 + 24 * 3), 277u);
  expect_rejected(with_entry(good, 0, 32, uint64_t{1} << 40), StatusCode::kCorruption, "field block 0 at byte 32");
  expect_rejected(with_entry(good, 0, 32, UINT64_MAX), StatusCode::kCorruption, "outside the block region");
  expect_rejected(with_entry(good, 0, UINT64_MAX - 5, 10), StatusCode::kCorruption, "outside the block region");
  expect_rejected(with_entry(good, 0, 33, 144), StatusCode::kCorruption, "field block 0 at byte 33");
  expect_rejected(with_entry(good, 1, 170, 96), StatusCode::kCorruption, "overlapping");
  expect_rejected(with_entry(good, 1, 20, 96), StatusCode::kCorruption, "outside the block region");
  expect_rejected(with_entry(good, 3, 176, 3), StatusCode::kCorruption, "overlap");
  // swap the field's two entries: out of order
  auto b = with_entry(good, 0, 181, 96);
  b = with_entry(b, 1, 32, 144);
  expect_rejected(b, StatusCode::kCorruption, "out of order");
  // entry counts that do not fit the index, or a section count that is not 2
  b = good;
  set_le64(b, i + 16, 3);
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "index");
  b = good;
  set_le64(b, i + 16, UINT64_MAX);
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "too large");
  b = good;
  set_le32(b, i, 3);
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "sections");
  // the index's codec id disagreeing with the metadata's
  b = good;
  set_le32(b, i + 8, 9);
  reseal(b);
  expect_rejected(b, StatusCode::kCorruption, "codec id");
}

TEST(ContainerRejects, CheckedBlockReads) {
  auto b = pack_in_memory(small_space(), {3, 4, 3}, {3, 4, 3});
  b[181 + 10] ^= 0x40;                                                         // inside field block 1
  auto r = ContainerReader::open(MemoryFile::borrowing(b, "t.cspz")).value();  // blocks are checked lazily
  std::span<const uint8_t> got;
  EXPECT_TRUE(r->read_block(Section::kField, 0, nullptr, &got).is_ok());
  const Status st = r->read_block(Section::kField, 1, nullptr, &got);
  EXPECT_EQ(st.code(), StatusCode::kCorruption);
  EXPECT_NE(st.message().find("field block 1 at byte 181"), std::string::npos) << st.message();
  const Status v = r->verify();
  EXPECT_NE(v.message().find("field block 1 at byte 181"), std::string::npos) << v.message();
}

}  // namespace
}  // namespace cspz
