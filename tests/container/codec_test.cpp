// The raw codecs against hand-computed bytes, the registry's dispatch, and box decoding
// against brute-force copies from the source arrays.
#include "cspz/codec.h"

#include <gtest/gtest.h>

#include <random>

#include "container/raw_codec.h"
#include "cspz/box_decoder.h"
#include "cspz/raw_pack.h"

namespace cspz {
namespace {

TEST(RawCodec, FieldIsFloat32LittleEndian) {
  std::vector<uint8_t> bytes;
  detail::encode_raw_field_block(std::vector<float>{1.0f, -2.5f}, &bytes);
  // 1.0f = 0x3f800000, -2.5f = 0xc0200000
  EXPECT_EQ(bytes, (std::vector<uint8_t>{0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x20, 0xc0}));
}

TEST(RawCodec, MaskIsBitPackedLsbFirst) {
  std::vector<uint8_t> bytes;
  detail::encode_raw_mask_block(std::vector<uint8_t>{1, 0, 1, 1, 0, 0, 0, 0, 1, 1}, &bytes);
  EXPECT_EQ(bytes, (std::vector<uint8_t>{0x0d, 0x03}));
  ContainerMetadata m;
  m.grid = Grid::make({{0, 9, 10}}).value();
  m.section(Section::kMask) = {"raw", 1, {10}, {}};
  const BlockTiling t = m.tiling(Section::kMask).value();
  auto dec = make_mask_decoder(DecoderContext{m, Section::kMask, t, true}).value();
  std::vector<uint8_t> out(10);
  ASSERT_TRUE(dec->decode_block(0, bytes, out).is_ok());
  EXPECT_EQ(out, (std::vector<uint8_t>{1, 0, 1, 1, 0, 0, 0, 0, 1, 1}));
  bytes[1] |= 0x10;  // a padding bit
  EXPECT_EQ(dec->decode_block(0, bytes, out).code(), StatusCode::kCorruption);
  bytes.pop_back();  // too short
  const Status st = dec->decode_block(0, bytes, out);
  EXPECT_NE(st.message().find("mask block 0"), std::string::npos) << st.message();
}

TEST(CodecRegistry, DispatchesByIdAndChecksTheName) {
  ContainerMetadata m;
  m.grid = Grid::make({{0, 9, 10}}).value();
  m.section(Section::kField) = {"raw", 1, {5}, {}};
  const BlockTiling t = m.tiling(Section::kField).value();
  EXPECT_TRUE(make_field_decoder(DecoderContext{m, Section::kField, t, true}).is_ok());
  EXPECT_EQ(make_field_decoder(DecoderContext{m, Section::kField, t, false}).status().code(), StatusCode::kCorruption);
  m.section(Section::kField).codec = "dct";
  EXPECT_EQ(make_field_decoder(DecoderContext{m, Section::kField, t, true}).status().code(), StatusCode::kCorruption);
  m.section(Section::kField).codec_id = 99;
  EXPECT_EQ(make_field_decoder(DecoderContext{m, Section::kField, t, true}).status().code(), StatusCode::kUnsupported);
  EXPECT_EQ(codec_id_of(Section::kField, "raw").value(), 1u);
  EXPECT_EQ(codec_id_of(Section::kMask, "raw").value(), 1u);
  EXPECT_EQ(codec_id_of(Section::kMask, "nope").status().code(), StatusCode::kNotFound);
}

TEST(BoxDecoder, AnyBoxMatchesTheSourceForEveryRank) {
  std::mt19937 rng(7);
  for (int rank = 1; rank <= kMaxRank; ++rank) {
    std::vector<Axis> axes;
    std::vector<int64_t> fe, me;
    for (int a = 0; a < rank; ++a) {
      const int64_t n = std::uniform_int_distribution<int>(1, rank > 5 ? 3 : 5)(rng);
      axes.push_back({0, static_cast<double>(n - 1), n});
      fe.push_back(std::uniform_int_distribution<int64_t>(1, n)(rng));
      me.push_back(std::uniform_int_distribution<int64_t>(1, n)(rng));
    }
    SampledSpace s;
    s.grid = Grid::make(axes).value();
    for (int64_t i = 0; i < s.grid.size(); ++i) {
      s.field.push_back(static_cast<float>(i) * 0.25f - 3.0f);
      s.forbidden.push_back(static_cast<uint8_t>((i * 7 + 3) % 5 == 0));
    }
    std::vector<uint8_t> bytes;
    auto w = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
    ASSERT_TRUE(pack_raw({s.grid, s.info, "", fe, me, ""}, box_source_of(s), *w).is_ok());
    auto r = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
    auto dec = BoxDecoder::make(*r).value();
    for (int trial = 0; trial < 20; ++trial) {
      IndexBox box;
      for (int a = 0; a < rank; ++a) {
        const int64_t n = s.grid.shape()[a];
        box.lo[a] = std::uniform_int_distribution<int64_t>(0, n - 1)(rng);
        box.hi[a] = std::uniform_int_distribution<int64_t>(box.lo[a] + 1, n)(rng);
      }
      const auto n = static_cast<size_t>(box.voxels(rank));
      std::vector<float> f(n);
      std::vector<uint8_t> m(n);
      ASSERT_TRUE(dec->decode_box(box, f, m).is_ok());
      // brute force: walk the box in C order by counting
      Coord c = box.lo;
      for (size_t k = 0; k < n; ++k) {
        const auto flat = static_cast<size_t>(s.grid.flat_index(c));
        ASSERT_EQ(f[k], s.field[flat]) << "rank " << rank << " voxel " << voxel_to_string(c, rank);
        ASSERT_EQ(m[k], s.forbidden[flat]);
        next_coord(rank, box.lo, box.hi, c);
      }
    }
  }
}

}  // namespace
}  // namespace cspz
