// The mixed-block context walk against a brute-force evaluation of its documented rule, and
// the pieces the context model is made of.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "entropy/logistic_mixer.h"
#include "mask/base64.h"
#include "mask/context_prior.h"
#include "mask/context_search.h"
#include "mask/mixed_block_context.h"
#include "mask/prior_table_coder.h"
#include "mask/probability_refiner.h"
#include "test_masks.h"

namespace cspz::detail {
namespace {

TEST(MaskContext, WalkMatchesTheNeighbourRuleAtEveryVoxel) {
  std::mt19937 rng(5);
  for (int rank = 1; rank <= 6; ++rank) {
    const std::vector<MaskOffset> pool = mask_offset_candidates(rank);
    for (int trial = 0; trial < 4; ++trial) {
      MaskContextTemplate tmpl;
      tmpl.rank = rank;
      std::vector<MaskOffset> shuffled = pool;
      std::shuffle(shuffled.begin(), shuffled.end(), rng);
      shuffled.resize(std::min<size_t>(shuffled.size(), kMaskTemplateMax));
      tmpl.offsets = shuffled;
      ASSERT_TRUE(tmpl.validate().is_ok());
      Coord shape{};
      int64_t n = 1;
      for (int a = 0; a < rank; ++a) {
        shape[a] = 1 + static_cast<int64_t>(rng() % (rank <= 3 ? 7 : 4));
        n *= shape[a];
      }
      std::vector<uint8_t> truth(static_cast<size_t>(n));
      for (auto& v : truth) v = rng() % 2;
      std::vector<uint8_t> walked(truth.size(), 0);
      int64_t visited = 0;
      walk_mixed_block(tmpl, shape, walked.data(), [&](uint32_t ctx, int64_t i) {
        EXPECT_EQ(i, visited) << "C order";
        Coord c{};
        int64_t rest = i;
        for (int a = rank - 1; a >= 0; --a) {
          c[a] = rest % shape[a];
          rest /= shape[a];
        }
        // The documented rule: each neighbour by mask_neighbour_delta; a missing one (delta 0)
        // reads the first present neighbour in template order (0 when none is); bit K says
        // some neighbour was missing.
        std::vector<int> value(tmpl.offsets.size(), -1);
        for (size_t k = 0; k < value.size(); ++k) {
          const int64_t d = mask_neighbour_delta(tmpl.offsets[k], c, shape, rank);
          if (d != 0) value[k] = truth[static_cast<size_t>(i + d)];
        }
        const uint32_t want = testing::documented_mask_context(value);
        EXPECT_EQ(ctx, want) << "rank " << rank << " voxel " << i;
        ++visited;
        return truth[static_cast<size_t>(i)];
      });
      EXPECT_EQ(visited, n);
      EXPECT_EQ(walked, truth);
    }
  }
}

TEST(MaskContext, NeighbourRuleClampsIntoTheBlockAndKeepsOrder) {
  const Coord shape{4, 4};
  // Inside: plain offset.
  EXPECT_EQ(mask_neighbour_delta(MaskOffset{-1, 1}, Coord{2, 1}, shape, 2), -4 + 1);
  // Past the upper face along axis 1: clamped to (-1, 0).
  EXPECT_EQ(mask_neighbour_delta(MaskOffset{-1, 1}, Coord{2, 3}, shape, 2), -4);
  // Past the lower face along axis 0: clamped to (0, +1), which follows the voxel: free.
  EXPECT_EQ(mask_neighbour_delta(MaskOffset{-1, 1}, Coord{0, 1}, shape, 2), 0);
  // Two back from coordinate 1: one back.
  EXPECT_EQ(mask_neighbour_delta(MaskOffset{0, -2}, Coord{3, 1}, shape, 2), -1);
}

TEST(MaskContext, TemplateValidationRejectsBadOffsets) {
  MaskContextTemplate t;
  t.rank = 2;
  t.offsets = {MaskOffset{0, 1}};
  EXPECT_FALSE(t.validate().is_ok());  // follows the voxel
  t.offsets = {MaskOffset{0, -1}, MaskOffset{0, -1}};
  EXPECT_FALSE(t.validate().is_ok());  // repeated
  t.offsets = {MaskOffset{0, -3}};
  EXPECT_FALSE(t.validate().is_ok());  // too far
  t.offsets = {MaskOffset{0, 0, -1}};
  EXPECT_FALSE(t.validate().is_ok());  // past the rank
  t.offsets = {MaskOffset{-1, 1}, MaskOffset{0, -1}};
  EXPECT_TRUE(t.validate().is_ok());
}

TEST(MaskContext, PriorProbabilitiesAreTheCodesComplement) {
  std::vector<uint8_t> codes;
  for (int c = 0; c <= kPriorCodeMax; c += 7) codes.push_back(static_cast<uint8_t>(c));
  codes.push_back(kPriorUnused);
  const std::vector<uint16_t> p0 = prior_p0_of_codes(codes);
  ASSERT_EQ(p0.size(), codes.size());
  for (size_t i = 0; i + 1 < codes.size(); ++i) {
    // The rule of context_prior.h: q1 = 2^(c/8) as round(2^((c mod 8)/8) 2^16) 2^(c div 8) / 2^16,
    // rounded down, below the middle; mirrored above.
    const int c = codes[i];
    auto low = [](int k) {
      return static_cast<double>((std::llround(std::pow(2.0, (k % 8) / 8.0) * 65536.0) << (k / 8)) >> 16);
    };
    const double q1 = c <= 120 ? low(c) : 65536.0 - low(240 - c);
    EXPECT_EQ(p0[i], static_cast<uint16_t>(std::clamp(65536.0 - q1, 1.0, 65535.0))) << "code " << c;
  }
  EXPECT_EQ(p0.back(), 0) << "an unused context has no prior";
}

TEST(MaskContext, PriorTableRoundTripsAndRejectsTruncation) {
  std::mt19937 rng(9);
  for (size_t count : {size_t{1}, size_t{2}, size_t{64}, size_t{4096}}) {
    std::vector<uint8_t> codes(count);
    for (auto& c : codes) c = rng() % 3 == 0 ? kPriorUnused : static_cast<uint8_t>(rng() % (kPriorCodeMax + 1));
    const std::vector<uint8_t> bytes = encode_prior_table(codes);
    auto back = decode_prior_table(bytes, count);
    ASSERT_TRUE(back.is_ok()) << back.status().to_string();
    EXPECT_EQ(*back, codes) << count;
    if (count == 4096) {
      EXPECT_EQ(decode_prior_table(std::span<const uint8_t>(bytes.data(), bytes.size() / 2), count).status().code(),
                StatusCode::kCorruption);
    }
  }
  // A table of one repeated code costs far less than a byte per code.
  const std::vector<uint8_t> same(4096, 7);
  EXPECT_LT(encode_prior_table(same).size(), 100u);
}

TEST(MaskContext, PriorCodesFollowTheCounts) {
  EXPECT_EQ(prior_code_from_counts(0, 0), kPriorUnused);
  EXPECT_EQ(prior_code_q1(prior_code_from_counts(500, 500)), 32768u);
  const double p = prior_code_q1(prior_code_from_counts(999, 1)) / 65536.0;
  EXPECT_NEAR(p, 1.5 / 1001.0, 1.5 / 1001.0 * 0.1);
  EXPECT_GT(prior_code_q1(prior_code_from_counts(1, 999)), 65000u);
}

TEST(MaskContext, RefinerStartsAsTheIdentityAndLearnsWhatFollows) {
  ProbabilityRefiner<2> r;
  r.reset();
  // Fresh: knot i holds squash16 at logit (i - 16) * 256, and p is refined to the linear
  // interpolation at stretch16(p) between the two knots around it (computed here in doubles from
  // the logistic function; squash16's own knots are rounded and interpolated, so allow 16 units).
  for (uint32_t p = 16; p < 65536; p += 997) {
    const int32_t st = stretch16(p) + 4096;
    const double f = (st & 255) / 256.0, x0 = ((st >> 8) - 16) * 256.0;
    auto logistic = [](double x) { return 65536.0 / (1.0 + std::exp(-x / 256.0)); };
    const double want = (1 - f) * logistic(x0) + f * logistic(x0 + 256.0);
    EXPECT_NEAR(static_cast<double>(r.refine(p, 1)), want, 16.0) << p;
  }
  // A probability of 1/2 always followed by 1 in context 0 moves towards 1 there, not in context 1.
  for (int i = 0; i < 200; ++i) {
    r.refine(32768, 0);
    r.update(1);
  }
  EXPECT_GT(r.refine(32768, 0), 60000u);
  EXPECT_NEAR(static_cast<double>(r.refine(32768, 1)), 32768.0, 300.0);
}

TEST(MaskContext, TemplateLengthIsBoundedByTheBlockSize) {
  // The limit: bit_width(voxels) + 2, at most kMaskTemplateMax (20).
  EXPECT_EQ(mask_template_limit(1), 3);
  EXPECT_EQ(mask_template_limit(4096), 15);  // 4^6: bit_width 13
  EXPECT_EQ(mask_template_limit(4095), 14);
  EXPECT_EQ(mask_template_limit(1'000'000), 20);  // bit_width 20, capped
  EXPECT_EQ(mask_template_limit(6'859'000), 20);
}

TEST(MaskContext, Base64RoundTripsAndRejectsJunk) {
  std::mt19937 rng(2);
  for (size_t n = 0; n < 10; ++n) {
    std::vector<uint8_t> b(n);
    for (auto& v : b) v = static_cast<uint8_t>(rng());
    auto back = base64_decode(base64_encode(b));
    ASSERT_TRUE(back.is_ok());
    EXPECT_EQ(*back, b);
  }
  EXPECT_EQ(base64_encode(std::vector<uint8_t>{'M', 'a'}), "TWE=");
  EXPECT_FALSE(base64_decode("TW=E").is_ok());
  EXPECT_FALSE(base64_decode("T!E=").is_ok());
  EXPECT_FALSE(base64_decode("TWE").is_ok());
}

}  // namespace
}  // namespace cspz::detail
