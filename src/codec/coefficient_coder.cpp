#include "codec/coefficient_coder.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <memory>
#include <string>

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {

constexpr int kBands = 13;
constexpr int kBuckets = 9;
constexpr int kBandGroups = 3;
constexpr int kPairBuckets = 6;
constexpr int kSlabBands = 13;

int bucket_of(uint32_t v) {
  if (v <= 2) return static_cast<int>(v);
  const int b = std::bit_width(v - 1) + 1;
  return b < kBuckets - 1 ? b : kBuckets - 1;
}

int band_group(int band) { return band < 4 ? 0 : (band < 8 ? 1 : 2); }

struct CoefficientModels {
  AdaptiveBit slab[kMaxRank][kSlabBands][kPairBuckets][kPairBuckets];
  AdaptiveBit nonzero[kBands][kPairBuckets][kPairBuckets];
  AdaptiveBit negative[3][3];
  AdaptiveUIntModel magnitude[kBuckets][kBandGroups];
};

class EncodeSide {
 public:
  explicit EncodeSide(std::vector<uint8_t>* out) : enc_(out) {}
  int bit(AdaptiveBit& m, int value) {
    enc_.encode(m, value);
    return value;
  }
  uint32_t uint(AdaptiveUIntModel& m, uint32_t value) {
    m.encode(enc_, value);
    return value;
  }
  bool failed() const { return false; }
  void finish() { enc_.finish(); }

 private:
  BinaryRangeEncoder enc_;
};

class DecodeSide {
 public:
  explicit DecodeSide(std::span<const uint8_t> in) : dec_(in) {}
  int bit(AdaptiveBit& m, int) { return dec_.decode(m); }
  uint32_t uint(AdaptiveUIntModel& m, uint32_t) {
    uint32_t v = 0;
    if (!m.decode(dec_, &v) || v >= 1073741823u) failed_ = true;
    return failed_ ? 0 : v;
  }
  bool failed() const { return failed_ || dec_.overrun(); }

 private:
  BinaryRangeDecoder dec_;
  bool failed_ = false;
};

// The significance tree: level d < rank - 1 holds one flag per prefix (k_0..k_d) saying whether
// any coefficient with that prefix is nonzero; the last level is the coefficients themselves.
// Flags and coefficients are visited depth first in C order, and a level's entries are coded
// only below a nonzero parent. The same walk encodes (arrays filled beforehand) and decodes
// (arrays filled as it goes).
template <typename Side>
class TreeWalk {
 public:
  TreeWalk(int rank, const Coord& box, int32_t* q, Side& side) : rank_(rank), box_(box), q_(q), side_(side) {
    int64_t size = 1;
    for (int d = 0; d < rank; ++d) {
      size *= box[d];
      if (d < rank - 1) level_[d].assign(static_cast<size_t>(size), 0u);
    }
    int64_t s = 1;
    for (int a = rank - 1; a >= 0; --a) {
      stride_[a] = s;
      s *= box[a];
    }
  }

  // Fills the flag levels from q (encoding).
  void build_levels() {
    if (rank_ < 2) return;
    const int last = rank_ - 1;
    const int64_t lines = static_cast<int64_t>(level_[last - 1].size());
    for (int64_t i = 0; i < lines; ++i) {
      uint32_t m = 0;
      for (int64_t k = 0; k < box_[last]; ++k) m = std::max(m, static_cast<uint32_t>(std::abs(q_[i * box_[last] + k])));
      level_[last - 1][static_cast<size_t>(i)] = m;
    }
    for (int d = last - 2; d >= 0; --d) {
      const int64_t n = static_cast<int64_t>(level_[d].size());
      for (int64_t i = 0; i < n; ++i) {
        uint32_t m = 0;
        for (int64_t k = 0; k < box_[d + 1]; ++k) m = std::max(m, level_[d + 1][static_cast<size_t>(i * box_[d + 1] + k)]);
        level_[d][static_cast<size_t>(i)] = m;
      }
    }
  }

  void run(CoefficientModels& m) {
    models_ = &m;
    visit(0, 0);
  }

 private:
  // Codes the entries below `parent` at level d; returns their largest |q|.
  uint32_t visit(int d, int64_t parent) {
    uint32_t largest = 0;
    if (side_.failed()) return 0;
    if (d >= rank_ - 1 || d >= kMaxRank - 1) {  // the coefficients (d == rank - 1)
      for (int64_t k = 0; k < box_[d]; ++k) {
        k_[d] = k;
        largest = std::max(largest, code_coefficient(parent * box_[d] + k));
      }
      return largest;
    }
    std::vector<uint32_t>& level = level_[d];
    for (int64_t k = 0; k < box_[d]; ++k) {
      k_[d] = k;
      const int64_t idx = parent * box_[d] + k;
      // Invariant: the entries k - e_a (a <= d) of this level are complete.
      uint32_t near = 0, far = 0;
      int64_t level_stride = 1;
      int64_t l1 = 0;
      for (int a = d; a >= 0; --a) {
        if (k_[a] >= 1) near += level[static_cast<size_t>(idx - level_stride)];
        if (k_[a] >= 2) far += level[static_cast<size_t>(idx - 2 * level_stride)];
        level_stride *= box_[a];
        l1 += k_[a];
      }
      const int band = static_cast<int>(std::min<int64_t>(l1, kSlabBands - 1));
      const int bn = std::min(bucket_of(near), kPairBuckets - 1), bf = std::min(bucket_of(far), kPairBuckets - 1);
      const int f = side_.bit(models_->slab[d][band][bn][bf], level[static_cast<size_t>(idx)] != 0);
      level[static_cast<size_t>(idx)] = f ? visit(d + 1, idx) : 0u;
      largest = std::max(largest, level[static_cast<size_t>(idx)]);
      if (side_.failed()) return 0;
    }
    return largest;
  }

  // Returns |q[i]|.
  uint32_t code_coefficient(int64_t i) {
    uint32_t near = 0, far = 0;
    int near_sign = 0, far_sign = 0;  // the first nonzero neighbour's sign: 0 none, 1 +, 2 -
    int64_t l1 = 0;
    for (int a = rank_ - 1; a >= 0; --a) {
      l1 += k_[a];
      if (k_[a] >= 1) {
        const int32_t v = q_[i - stride_[a]];
        near += static_cast<uint32_t>(std::abs(v));
        if (near_sign == 0 && v != 0) near_sign = v > 0 ? 1 : 2;
        if (k_[a] >= 2) {
          const int32_t w = q_[i - 2 * stride_[a]];
          far += static_cast<uint32_t>(std::abs(w));
          if (far_sign == 0 && w != 0) far_sign = w > 0 ? 1 : 2;
        }
      }
    }
    const int band = static_cast<int>(std::min<int64_t>(l1, kBands - 1));
    const int32_t v = q_[i];
    const int bn = std::min(bucket_of(near), kPairBuckets - 1), bf = std::min(bucket_of(far), kPairBuckets - 1);
    if (!side_.bit(models_->nonzero[band][bn][bf], v != 0)) return 0;
    const bool negative = side_.bit(models_->negative[near_sign][far_sign], v < 0) != 0;
    const uint32_t mag = side_.uint(models_->magnitude[bucket_of(near + 2 * far)][band_group(band)], static_cast<uint32_t>(std::abs(v)) - 1) + 1;
    q_[i] = negative ? -static_cast<int32_t>(mag) : static_cast<int32_t>(mag);
    return mag;
  }

  int rank_;
  Coord box_;
  int32_t* q_;
  Side& side_;
  CoefficientModels* models_ = nullptr;
  Coord stride_{};
  Coord k_{};
  std::vector<uint32_t> level_[kMaxRank];  // the largest |q| below each prefix
};

}  // namespace

void encode_coefficients(int rank, const Coord& box, std::span<const int32_t> q, std::vector<uint8_t>* out) {
  auto models = std::make_unique<CoefficientModels>();
  EncodeSide side(out);
  // The walk only reads q when encoding.
  TreeWalk<EncodeSide> walk(rank, box, const_cast<int32_t*>(q.data()), side);
  walk.build_levels();
  walk.run(*models);
  side.finish();
}

Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, std::span<int32_t> q) {
  auto models = std::make_unique<CoefficientModels>();
  std::fill(q.begin(), q.end(), 0);
  DecodeSide side(in);
  TreeWalk<DecodeSide> walk(rank, box, q.data(), side);
  walk.run(*models);
  if (side.failed()) return Status::corruption("field block coefficients: truncated or out of range");
  return Status::ok();
}

}  // namespace cspz::detail
