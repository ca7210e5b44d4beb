// The tt payload's reader against bad input: every truncation and many byte flips must give an
// error or a valid decode, never a crash or an unchecked allocation; and the header checks name
// what is wrong.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "codec/tt_encoder.h"
#include "codec/tt_field_decoder.h"
#include "codec/tt_payload.h"

namespace cspz {
namespace {

struct Coded {
  Grid grid;
  BlockTiling tiling;
  std::vector<uint8_t> payload;
  detail::TtCodecParams params;  // with the bond ranks the section would store
};

// A noisy rank-4 field whose payload has cores and corrections.
Coded coded_field() {
  Coded c;
  c.grid = *Grid::make(std::vector<Axis>(4, Axis{0.0, 1.0, 7}));
  std::vector<float> values(static_cast<size_t>(c.grid.size()));
  std::vector<uint8_t> forbidden(values.size(), 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int64_t i = 0; i < c.grid.size(); ++i) {
    const Coord v = c.grid.voxel_of(i);
    values[static_cast<size_t>(i)] = static_cast<float>(std::sin(0.3 * static_cast<double>(v[0] + v[1])) *
                                                            std::cos(0.2 * static_cast<double>(v[2] - v[3])) +
                                                        noise(rng));
    forbidden[static_cast<size_t>(i)] = (v[0] == 6 && v[1] == 6) ? 1 : 0;
  }
  auto e = detail::encode_tt_field(4, c.grid.shape(), values, forbidden, {detail::TtBoundKind::kMaxAbs, 0.01});
  EXPECT_TRUE(e.is_ok());
  EXPECT_GT(e->corrections, 0);
  c.payload = e->payload;
  c.params.ranks.assign(e->bond + 1, e->bond + 4);
  c.tiling = *BlockTiling::make(c.grid, std::vector<int64_t>{7});
  return c;
}

// Decodes through every path; returns whether all of them accepted the bytes.
bool try_decode(const Coded& c, std::span<const uint8_t> bytes) {
  detail::TtFieldDecoder dec(c.params, c.tiling);
  std::vector<float> out(static_cast<size_t>(c.grid.size()));
  const bool whole = dec.decode_block(0, bytes, out).is_ok();
  detail::TtDecoded decoded;
  // The decoder also holds the payload to the section's bond ranks.
  const bool parsed =
      bytes.empty() || (detail::decode_tt_payload(bytes, 4, c.grid.shape(), &decoded).is_ok() &&
                        std::equal(c.params.ranks.begin(), c.params.ranks.end(), decoded.header.bond + 1));
  std::vector<uint8_t> scratch(dec.scratch_bytes());
  alignas(64) static uint8_t slot[1 << 18];
  BlockForm form = BlockForm::kDecoded;
  const bool loaded = dec.load_block(0, bytes, 1000, slot, scratch, &form).is_ok();
  if (loaded && form == BlockForm::kSparse) {
    for (int64_t i = 0; i < c.grid.size(); i += 97) (void)dec.sparse_value(slot, c.grid.voxel_of(i));
  }
  EXPECT_EQ(whole, parsed);
  EXPECT_EQ(whole, loaded);
  return whole && parsed && loaded;
}

TEST(TtPayload, EveryTruncationIsAnErrorOrAValidDecode) {
  const Coded c = coded_field();
  ASSERT_TRUE(try_decode(c, c.payload));
  size_t shortest_accepted = c.payload.size();
  for (size_t n = c.payload.size() - 1; n >= 1; --n) {
    if (try_decode(c, std::span<const uint8_t>(c.payload).first(n))) shortest_accepted = n;
  }
  // The decoder reads exactly the bytes the encoder wrote, and up to 4 past the input's end as
  // zeros (a writer may cut that many zero bytes off the flush): only such a cut may decode.
  EXPECT_GE(shortest_accepted, c.payload.size() - 4);
}

TEST(TtPayload, ByteFlipsNeverCrash) {
  const Coded c = coded_field();
  std::mt19937 rng(9);
  std::vector<uint8_t> bytes;
  for (int trial = 0; trial < 3000; ++trial) {
    bytes = c.payload;
    const int flips = 1 + trial % 3;
    for (int f = 0; f < flips; ++f) {
      // Half the flips in the header, where every field is checked.
      const size_t at = trial % 2 == 0 ? rng() % std::min<size_t>(bytes.size(), 24) : rng() % bytes.size();
      bytes[at] ^= static_cast<uint8_t>(1 + rng() % 255);
    }
    (void)try_decode(c, bytes);
  }
}

TEST(TtPayload, HeaderChecksNameTheField) {
  const Coded c = coded_field();
  detail::TtPayloadHeader h;
  ASSERT_TRUE(detail::read_tt_header(c.payload, 4, c.grid.shape(), &h).is_ok());
  auto message = [&](std::vector<uint8_t> b, int rank = 4) {
    const Status st = detail::read_tt_header(b, rank, c.grid.shape(), &h);
    EXPECT_EQ(st.code(), StatusCode::kCorruption);
    return st.message();
  };
  EXPECT_NE(message(c.payload, 5).find("rank"), std::string::npos);
  std::vector<uint8_t> b = c.payload;
  b[1] = 8;  // axis 0: 8 samples
  EXPECT_NE(message(b).find("axis 0"), std::string::npos);
  b = c.payload;
  b[5] = 0;  // bond r_1 = 0
  EXPECT_NE(message(b).find("r_1"), std::string::npos);
  b = c.payload;
  b[5] = 64;  // r_1 above 7
  EXPECT_NE(message(b).find("r_1"), std::string::npos);
  b = c.payload;
  b[8] = b[9] = b[10] = 0xFF;  // the base step's bytes: NaN
  b[11] = 0xFF;
  EXPECT_NE(message(b).find("step"), std::string::npos);
  EXPECT_NE(message(std::vector<uint8_t>(c.payload.begin(), c.payload.begin() + 3)).find("cut short"),
            std::string::npos);
}

}  // namespace
}  // namespace cspz
