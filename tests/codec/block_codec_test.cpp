// One block through the codec: entropy coder and payload round trips, the encoder's bound on
// every free voxel, and sparse evaluation against the block decode.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "codec/block_encoder.h"
#include "codec/block_payload.h"
#include "codec/block_reconstruct.h"
#include "codec/coefficient_coder.h"
#include "codec/sparse_block.h"

namespace cspz::detail {
namespace {

Coord shape_of(std::vector<int64_t> dims) {
  Coord c;
  c.fill(1);
  for (size_t a = 0; a < dims.size(); ++a) c[a] = dims[a];
  return c;
}

int64_t voxels(int rank, const Coord& s) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= s[a];
  return n;
}

// The dense C-order box of a tree's coefficients.
std::vector<int32_t> dense_of(const CoefficientTree& tree) {
  const int rank = tree.rank();
  std::vector<int32_t> q(static_cast<size_t>(voxels(rank, tree.box())), 0);
  tree.for_each_nonzero([&](const Coord& k, int32_t v) {
    int64_t flat = 0;
    for (int a = 0; a < rank; ++a) flat = flat * tree.box()[a] + k[a];
    q[static_cast<size_t>(flat)] = v;
  });
  return q;
}

// `tree` (holding q) encodes, decodes back to q, and its stream cut short is an error.
void expect_round_trip(int rank, const Coord& box, const CoefficientTree& tree, const std::vector<int32_t>& q) {
  std::vector<uint8_t> bytes;
  encode_coefficients(tree, &bytes);
  CoefficientTree back;
  ASSERT_TRUE(decode_coefficients(rank, box, bytes, &back).is_ok());
  EXPECT_EQ(dense_of(back), q);
  bytes.resize(bytes.size() / 2);
  EXPECT_FALSE(decode_coefficients(rank, box, bytes, &back).is_ok());
}

TEST(CoefficientTree, KeepsExactlyTheNonzeroCoefficientsOfTheBox) {
  // A 3 x 4 x 5 array of which the box 2 x 3 x 4 is read; the tree holds only nonzero lines.
  const Coord shape = shape_of({3, 4, 5}), box = shape_of({2, 3, 4});
  std::vector<int32_t> full(60, 0);
  full[(0 * 4 + 1) * 5 + 2] = 7;
  full[(1 * 4 + 2) * 5 + 0] = -3;
  full[(1 * 4 + 2) * 5 + 4] = 9;  // outside the box (k_2 = 4)
  full[(2 * 4 + 0) * 5 + 0] = 5;  // outside the box (k_0 = 2)
  CoefficientTree tree;
  tree.assign_dense(3, box, shape, full);
  EXPECT_EQ(tree.line_count(), 2);
  EXPECT_EQ(tree.node_count(1), 2);
  EXPECT_EQ(tree.max_abs(0, 0), 7u);
  std::vector<int32_t> want(24, 0);
  want[(0 * 3 + 1) * 4 + 2] = 7;
  want[(1 * 3 + 2) * 4 + 0] = -3;
  EXPECT_EQ(dense_of(tree), want);
}

TEST(CoefficientCoder, RoundTripsSparseAndDenseMagnitudes) {
  std::mt19937 rng(3);
  for (int rank : {1, 3, 6}) {
    const Coord box = rank == 1 ? shape_of({40}) : (rank == 3 ? shape_of({5, 6, 7}) : shape_of({3, 2, 4, 3, 2, 3}));
    const int64_t n = voxels(rank, box);
    std::vector<int32_t> q(static_cast<size_t>(n));
    std::geometric_distribution<int> mag(0.3);
    for (auto& v : q) {
      const int r = static_cast<int>(rng() % 4);
      v = r == 0 ? 0 : (r == 1 ? mag(rng) : -mag(rng) * 1000);
    }
    q[0] = 1 << 29;
    CoefficientTree tree;
    tree.assign_dense(rank, box, box, q);
    ASSERT_EQ(dense_of(tree), q);
    expect_round_trip(rank, box, tree, q);
  }
}

// Coefficients that are symmetric under swaps of axes (the mirror contexts' case), with some
// broken pairs: equal, negated, one larger or smaller, zeroed, and nonzero against a zero.
TEST(CoefficientCoder, RoundTripsNearlySymmetricCoefficients) {
  std::mt19937 rng(5);
  for (int rank : {2, 3, 5, 6}) {
    SCOPED_TRACE(testing::Message() << "rank " << rank);
    const int64_t edge = rank <= 3 ? 9 : 5;
    Coord box = shape_of(std::vector<int64_t>(static_cast<size_t>(rank), edge));
    box[rank - 1] = edge - 1;  // one axis shorter: some mirrors fall outside the box
    const int64_t n = voxels(rank, box);
    // The value of a sorted index, so that every permutation of k shares it.
    const Coord cube = shape_of(std::vector<int64_t>(static_cast<size_t>(rank), edge));
    std::vector<int32_t> by_sorted(static_cast<size_t>(voxels(rank, cube)));
    std::geometric_distribution<int> mag(0.2);
    for (auto& v : by_sorted) v = (rng() % 3 == 0) ? 0 : (mag(rng) + 1) * (rng() % 2 ? 1 : -1);
    std::vector<int32_t> q(static_cast<size_t>(n)), symmetric(q.size());
    for (int64_t i = 0; i < n; ++i) {
      Coord k{};
      int64_t r = i;
      for (int a = rank - 1; a >= 0; --a) {
        k[a] = r % box[a];
        r /= box[a];
      }
      std::vector<int64_t> sorted(k.begin(), k.begin() + rank);
      std::sort(sorted.begin(), sorted.end());
      int64_t flat = 0;
      for (int64_t d : sorted) flat = flat * edge + d;
      int32_t v = by_sorted[static_cast<size_t>(flat)];
      symmetric[static_cast<size_t>(i)] = v;
      switch (rng() % 12) {
        case 0:
          v = -v;
          break;
        case 1:
          v += 1;
          break;
        case 2:
          v = v > 1 ? v - 1 : v + 3;
          break;
        case 3:
          v = 0;
          break;
        case 4:
          v = v == 0 ? 4 : v;
          break;
        case 5:
          v *= 100;
          break;
        default:
          break;
      }
      q[static_cast<size_t>(i)] = v;
    }
    CoefficientTree tree;
    tree.assign_dense(rank, box, box, q);
    expect_round_trip(rank, box, tree, q);
    // The mirrors make the exactly symmetric array cheaper than its values in random places.
    std::vector<int32_t> shuffled = symmetric;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    std::vector<uint8_t> sym_bytes, shuffled_bytes;
    tree.assign_dense(rank, box, box, symmetric);
    encode_coefficients(tree, &sym_bytes);
    tree.assign_dense(rank, box, box, shuffled);
    encode_coefficients(tree, &shuffled_bytes);
    EXPECT_LT((rank >= 5 ? 2 : 1) * sym_bytes.size(), shuffled_bytes.size())
        << sym_bytes.size() << " vs " << shuffled_bytes.size();
  }
}

TEST(BlockPayload, RejectsUnknownKindAndOversizedBox) {
  const Coord shape = shape_of({4, 4});
  QuantizedBlock b;
  EXPECT_FALSE(read_block_payload(2, shape, std::vector<uint8_t>{9}, &b).is_ok());
  std::vector<uint8_t> bytes = {2, 0, 0, 0, 0, 0, 0, 128, 63, 5, 1};  // K_0 = 5 > 4
  EXPECT_FALSE(read_block_payload(2, shape, bytes, &b).is_ok());
  EXPECT_FALSE(read_block_payload(2, shape, std::vector<uint8_t>{1, 0, 0}, &b).is_ok());
}

// A smooth field with a jump, on a block of odd edges; some voxels forbidden.
struct TestBlock {
  int rank;
  Coord shape;
  std::vector<float> values;
  std::vector<uint8_t> forbidden;
};

TestBlock make_block(int rank, std::vector<int64_t> dims, bool jump) {
  TestBlock t{rank, shape_of(dims), {}, {}};
  const int64_t n = voxels(rank, t.shape);
  t.values.resize(static_cast<size_t>(n));
  t.forbidden.resize(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    int64_t r = i;
    double phase = 0.0, first = 0.0;
    for (int a = rank - 1; a >= 0; --a) {
      const double x = static_cast<double>(r % t.shape[a]) / static_cast<double>(t.shape[a]);
      phase += (a + 1) * x;
      if (a == 0) first = x;
      r /= t.shape[a];
    }
    t.values[static_cast<size_t>(i)] = static_cast<float>(3.0 * std::cos(phase) + (jump && first > 0.5 ? 2.0 : 0.0));
    t.forbidden[static_cast<size_t>(i)] = (i % 7 == 3) ? 1 : 0;
  }
  return t;
}

void decode_payload(const QuantizerShape& qs, const TestBlock& t, const std::vector<uint8_t>& bytes,
                    std::vector<float>* out, QuantizedBlock* parsed) {
  ASSERT_TRUE(read_block_payload(t.rank, t.shape, bytes, parsed).is_ok());
  out->resize(t.values.size());
  ReconstructScratch scratch;
  reconstruct_block(qs, t.rank, t.shape, *parsed, *out, &scratch);
}

TEST(BlockEncoder, MaxAbsErrorHoldsOnEveryFreeVoxel) {
  for (int rank = 1; rank <= 6; ++rank) {
    std::vector<int64_t> dims(static_cast<size_t>(rank), 5);
    dims[0] = 7;
    for (bool jump : {false, true}) {
      for (double tol : {1e-1, 1e-3, 1e-5}) {
        for (const QuantizerShape qs :
             {QuantizerShape{0.0, FrequencyNorm::kL2}, QuantizerShape{0.5, FrequencyNorm::kL1}}) {
          SCOPED_TRACE(testing::Message()
                       << "rank " << rank << " jump " << jump << " tol " << tol << " slope " << qs.slope);
          const TestBlock t = make_block(rank, dims, jump);
          BlockEncoder enc;
          std::vector<uint8_t> bytes;
          BlockErrorStats stats;
          ASSERT_TRUE(
              enc.encode(qs, rank, t.shape, t.values, t.forbidden, {BlockBound::kMaxAbsError, tol, 0.5}, &bytes, &stats)
                  .is_ok());
          std::vector<float> out;
          QuantizedBlock parsed;
          decode_payload(qs, t, bytes, &out, &parsed);
          double worst = 0.0;
          for (size_t i = 0; i < out.size(); ++i) {
            if (!t.forbidden[i]) worst = std::max(worst, std::abs(static_cast<double>(out[i]) - t.values[i]));
          }
          EXPECT_LE(worst, tol);
          EXPECT_EQ(worst, stats.max_abs_error);
          EXPECT_LE(bytes.size(), 1 + t.values.size() * 4);
        }
      }
    }
  }
}

TEST(BlockEncoder, MeanSquareBoundHolds) {
  const TestBlock t = make_block(4, {6, 5, 4, 7}, true);
  BlockEncoder enc;
  std::vector<uint8_t> bytes;
  BlockErrorStats stats;
  const double mse = 1e-4;
  ASSERT_TRUE(
      enc.encode({}, 4, t.shape, t.values, t.forbidden, {BlockBound::kMeanSquare, mse, 0.5}, &bytes, &stats).is_ok());
  std::vector<float> out;
  QuantizedBlock parsed;
  decode_payload({}, t, bytes, &out, &parsed);
  double sse = 0.0;
  int64_t free = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    if (t.forbidden[i]) continue;
    const double e = out[i] - static_cast<double>(t.values[i]);
    sse += e * e;
    ++free;
  }
  EXPECT_LE(sse / static_cast<double>(free), mse);
}

TEST(BlockEncoder, AllForbiddenCostsNothingAndConstantIsMeanOnly) {
  TestBlock t = make_block(3, {3, 4, 5}, false);
  BlockEncoder enc;
  std::vector<uint8_t> bytes;
  BlockErrorStats stats;
  std::vector<uint8_t> all(t.values.size(), 1);
  ASSERT_TRUE(enc.encode({}, 3, t.shape, t.values, all, {BlockBound::kMaxAbsError, 1e-3, 0.5}, &bytes, &stats).is_ok());
  EXPECT_TRUE(bytes.empty());
  std::fill(t.values.begin(), t.values.end(), 2.5f);
  ASSERT_TRUE(
      enc.encode({}, 3, t.shape, t.values, t.forbidden, {BlockBound::kMaxAbsError, 1e-6, 0.5}, &bytes, &stats).is_ok());
  EXPECT_EQ(bytes.size(), 5u);
  EXPECT_EQ(stats.max_abs_error, 0.0);
}

TEST(SparseBlock, EqualsBlockDecodeBitForBit) {
  for (int rank : {1, 2, 3, 5, 6}) {
    // Rank 6 in blocks of 4^5 x 3: every voxel sums every term, so the cost grows as voxels^2.
    std::vector<int64_t> dims(static_cast<size_t>(rank), rank == 6 ? 4 : 6);
    dims.back() = rank == 1 ? 31 : (rank == 6 ? 3 : 5);
    const TestBlock t = make_block(rank, dims, true);
    const QuantizerShape qs{0.25, FrequencyNorm::kLInf};
    BlockEncoder enc;
    std::vector<uint8_t> bytes;
    BlockErrorStats stats;
    ASSERT_TRUE(
        enc.encode(qs, rank, t.shape, t.values, t.forbidden, {BlockBound::kMaxAbsError, 1e-4, 0.5}, &bytes, &stats)
            .is_ok());
    std::vector<float> out;
    QuantizedBlock parsed;
    decode_payload(qs, t, bytes, &out, &parsed);
    ASSERT_EQ(parsed.kind, BlockKind::kCoefficients);
    SparseBlock sparse;
    sparse.assign(qs, rank, t.shape, parsed);
    EXPECT_GT(sparse.nonzero_count(), 0);
    for (size_t i = 0; i < out.size(); ++i) {
      Coord local{};
      int64_t r = static_cast<int64_t>(i);
      for (int a = rank - 1; a >= 0; --a) {
        local[a] = r % t.shape[a];
        r /= t.shape[a];
      }
      ASSERT_EQ(sparse.value_at(local), out[i]) << "rank " << rank << " voxel " << i;
    }
  }
}

}  // namespace
}  // namespace cspz::detail
