#include "entropy/binary_range_coder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cspz::detail {
namespace {

// Bits drawn with P(1) = p in each of several contexts, coded and decoded back.
TEST(BinaryRangeCoder, RoundTripsAndApproachesEntropy) {
  for (double p : {0.5, 0.1, 0.01, 0.001, 0.9999}) {
    std::mt19937_64 rng(static_cast<uint64_t>(p * 1e6));
    std::bernoulli_distribution draw(p);
    const int n = 200000;
    std::vector<int> bits(n);
    for (int& b : bits) b = draw(rng);
    std::vector<uint8_t> bytes;
    {
      BinaryRangeEncoder enc(&bytes);
      AdaptiveBit m;
      for (int b : bits) enc.encode(m, b);
      enc.finish();
    }
    BinaryRangeDecoder dec(bytes);
    AdaptiveBit m;
    for (int i = 0; i < n; ++i) ASSERT_EQ(dec.decode(m), bits[i]) << "p=" << p << " bit " << i;
    EXPECT_FALSE(dec.overrun());
    // The source's entropy, from the closed form; an adaptive coder pays a little more.
    const double h = -(p * std::log2(p) + (1 - p) * std::log2(1 - p)) * n / 8.0;
    EXPECT_LT(static_cast<double>(bytes.size()), 1.03 * h + 64) << "p=" << p;
    EXPECT_GT(static_cast<double>(bytes.size()), 0.97 * h - 8) << "p=" << p;
  }
}

TEST(BinaryRangeCoder, RawBitsAndIntegersRoundTrip) {
  std::mt19937 rng(7);
  std::vector<uint32_t> values;
  for (int i = 0; i < 5000; ++i) {
    const int bits = std::uniform_int_distribution<int>(0, 32)(rng);
    values.push_back(bits == 32 ? static_cast<uint32_t>(rng()) : static_cast<uint32_t>(rng()) & ((1u << bits) - 1));
  }
  values.push_back(0xFFFFFFFFu);
  values.push_back(0);
  std::vector<uint8_t> bytes;
  {
    BinaryRangeEncoder enc(&bytes);
    AdaptiveUIntModel model;
    for (uint32_t v : values) {
      model.encode(enc, v);
      enc.encode_raw(v & 0x1F, 5);
    }
    enc.finish();
  }
  BinaryRangeDecoder dec(bytes);
  AdaptiveUIntModel model;
  for (uint32_t v : values) {
    uint32_t got = 0;
    ASSERT_TRUE(model.decode(dec, &got));
    ASSERT_EQ(got, v);
    ASSERT_EQ(dec.decode_raw(5), v & 0x1F);
  }
}

// Coding with an explicit probability is the same coder: a mirrored model's p0 gives the same
// bytes as the model path, and the decoder inverts it.
TEST(BinaryRangeCoder, ExplicitProbabilityMatchesTheModelPath) {
  std::mt19937_64 rng(11);
  std::vector<int> bits(50000);
  for (size_t i = 0; i < bits.size(); ++i) bits[i] = (rng() % 100) < (i % 1000 < 500 ? 3u : 80u);
  std::vector<uint8_t> via_model, via_p0;
  {
    BinaryRangeEncoder enc(&via_model);
    AdaptiveBit m(5);
    for (int b : bits) enc.encode(m, b);
    enc.finish();
  }
  {
    BinaryRangeEncoder enc(&via_p0);
    AdaptiveBit m(5);
    for (int b : bits) {
      enc.encode_with_p0(m.p0(), b);
      m.update(b);
    }
    enc.finish();
  }
  EXPECT_EQ(via_model, via_p0);
  BinaryRangeDecoder dec(via_p0);
  AdaptiveBit m(5);
  for (size_t i = 0; i < bits.size(); ++i) {
    const int b = dec.decode_with_p0(m.p0());
    ASSERT_EQ(b, bits[i]) << "bit " << i;
    m.update(b);
  }
  EXPECT_FALSE(dec.overrun());
}

// A model started at a probability: p0() is that probability; "settled" (seen >= 255) moves by
// 2^-max_shift of the distance at once, a fresh one (seen 0) by half of it.
TEST(AdaptiveBit, StartsAtTheGivenProbabilityAndRate) {
  const AdaptiveBit fresh(7, 40000, 0), settled(7, 40000, 255);
  EXPECT_EQ(fresh.p0(), 40000u);
  EXPECT_EQ(settled.p0(), 40000u);
  EXPECT_EQ(fresh.seen(), 0);
  EXPECT_EQ(settled.seen(), 255);
  AdaptiveBit a = fresh, b = settled;
  a.update(1);
  b.update(1);
  // P(0) in units of 2^-31 is 40000 * 2^15; a 1 removes p0 >> shift.
  const uint32_t start = 40000u << 15;
  EXPECT_EQ(a.p0(), (start - (start >> 1)) >> 15);
  EXPECT_EQ(b.p0(), (start - (start >> 7)) >> 15);
  EXPECT_EQ(AdaptiveBit(4, 1, 300).seen(), 255);
}

TEST(BinaryRangeCoder, TruncatedInputNeverDecodesToTheOriginal) {
  std::vector<uint8_t> bytes;
  {
    BinaryRangeEncoder enc(&bytes);
    AdaptiveUIntModel model;
    for (uint32_t v = 0; v < 2000; ++v) model.encode(enc, v * 7919u);
    enc.finish();
  }
  // A range decoder cannot always see truncation (the container's checksums do that); what it
  // must do is stay inside its input and never hand back the original values from cut data.
  for (size_t cut : {size_t{0}, size_t{1}, bytes.size() / 2, bytes.size() - 6}) {
    BinaryRangeDecoder dec(std::span<const uint8_t>(bytes.data(), cut));
    AdaptiveUIntModel model;
    bool same = true;
    for (uint32_t i = 0; i < 2000; ++i) {
      uint32_t v = 0;
      const bool ok = model.decode(dec, &v);
      same = same && ok && v == i * 7919u;
    }
    EXPECT_FALSE(same) << "cut at " << cut;
  }
}

}  // namespace
}  // namespace cspz::detail
