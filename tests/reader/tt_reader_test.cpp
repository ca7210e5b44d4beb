// The reader over a file whose field is a tensor train (one block): the cores are loaded at open,
// into a slot of the sparse form's size when the budget does not hold the decoded grid, and every
// answer equals the whole-grid decode bit for bit; a damaged field block fails only the queries
// that ask it.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "cspz/reader.h"
#include "dct_test_file.h"
#include "test_space.h"

namespace cspz {
namespace {

struct TtFile {
  std::vector<uint8_t> bytes;
  SampledSpace full;  // the whole file decoded by the container's decoders
};

TtFile make_tt_file() {
  SampledSpace s = test::irregular_space({{-90, 90, 12}, {-60, 60, 10}, {0, 45, 9}, {-30, 30, 8}});
  test::make_smooth(&s);
  TtFile f;
  f.bytes = test::pack_coded(s, FieldCodec::kTt, {}, {3});
  f.full = test::full_decode(f.bytes);
  return f;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every voxel's value from the reader against the full decode, bit for bit.
void expect_every_value_is_the_decode(const Reader& r, const SampledSpace& full) {
  for (int64_t i = 0; i < full.grid.size(); ++i) {
    float value = 0;
    ASSERT_TRUE(r.value_at(full.grid.voxel_of(i), &value).is_ok());
    ASSERT_TRUE(same_bits(value, full.field[static_cast<size_t>(i)])) << "voxel " << i;
  }
}

// 4 KiB does not hold the 34,560 decoded bytes: the cores stay sparse in a slot of their size,
// loaded once, at open. The default budget holds the decoded grid: loaded sparse at open, then
// decoded in place once the queries have asked enough of it (the cost rule).
TEST(ReaderOnTt, TheCoresAreLoadedAtOpenAndAnswerAsTheDecode) {
  const TtFile f = make_tt_file();
  ASSERT_FALSE(f.bytes.empty());
  ASSERT_EQ(f.full.field.size() * sizeof(float), 34560u);
  auto small = Reader::open_memory(f.bytes, {.cache_bytes = 4096}).value();
  EXPECT_EQ(small->stats().blocks_sparse, 1u) << "loaded at open";
  expect_every_value_is_the_decode(*small, f.full);
  EXPECT_EQ(small->stats().blocks_sparse, 1u) << "and never again";
  EXPECT_EQ(small->stats().blocks_decoded, 0u);

  auto big = Reader::open_memory(f.bytes).value();
  EXPECT_EQ(big->stats().blocks_sparse, 1u);
  expect_every_value_is_the_decode(*big, f.full);
  EXPECT_EQ(big->stats().blocks_decoded, 1u) << "asked every voxel: decoded in place";
  // A region of the whole grid, from the decoded slot.
  Region region;
  ASSERT_TRUE(big->region(f.full.grid.whole(), &region).is_ok());
  EXPECT_EQ(0, std::memcmp(region.field.data(), f.full.field.data(), f.full.field.size() * sizeof(float)));
}

// A region larger than the sparse form's cost is decoded once into temporary memory when the
// decoded grid does not fit, and equals the decode.
TEST(ReaderOnTt, RegionsOnASmallBudgetEqualTheDecode) {
  const TtFile f = make_tt_file();
  auto r = Reader::open_memory(f.bytes, {.cache_bytes = 4096}).value();
  const IndexBox box{{2, 1, 0, 3}, {9, 10, 4, 7}};
  Region region;
  ASSERT_TRUE(r->region(box, &region).is_ok());
  std::vector<float> want(region.field.size());
  copy_box_out(f.full.grid, box, f.full.field.data(), want.data());
  EXPECT_EQ(0, std::memcmp(want.data(), region.field.data(), want.size() * sizeof(float)));
}

// A field block whose bytes fail their checksum: the reader still opens, the mask answers, and
// every value query says which block is damaged.
TEST(ReaderOnTt, ADamagedFieldBlockFailsOnlyTheValueQueries) {
  TtFile f = make_tt_file();
  std::span<const uint8_t> block;
  {
    auto container = ContainerReader::open(MemoryFile::borrowing(f.bytes)).value();
    ASSERT_TRUE(container->read_block(Section::kField, 0, nullptr, &block).is_ok());
  }
  const auto at = static_cast<size_t>(block.data() - f.bytes.data()) + block.size() / 2;
  ASSERT_LT(at, f.bytes.size());
  f.bytes[at] ^= 0x5A;
  auto r = Reader::open_memory(f.bytes, {.cache_bytes = 4096}).value();
  EXPECT_EQ(r->stats().blocks_sparse, 0u);
  const Coord v = f.full.grid.voxel_of(77);
  bool free = false;
  EXPECT_TRUE(r->is_free_at(v, &free).is_ok());
  EXPECT_EQ(free, f.full.forbidden[77] == 0);
  float value = 0;
  const Status st = r->value_at(v, &value);
  EXPECT_EQ(st.code(), StatusCode::kCorruption);
  EXPECT_NE(st.to_string().find("field"), std::string::npos) << st.to_string();
}

}  // namespace
}  // namespace cspz
