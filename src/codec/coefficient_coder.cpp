#include "codec/coefficient_coder.h"

#include <bit>
#include <cstdlib>
#include <memory>

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {

constexpr int kBands = 13;
constexpr int kBuckets = 9;
constexpr int kBandGroups = 3;

int bucket_of(uint32_t v) {
  if (v <= 2) return static_cast<int>(v);
  const int b = std::bit_width(v - 1) + 1;
  return b < kBuckets - 1 ? b : kBuckets - 1;
}

int band_group(int band) { return band < 4 ? 0 : (band < 8 ? 1 : 2); }

struct CoefficientModels {
  AdaptiveBit nonzero[kBands][kBuckets];
  AdaptiveBit negative[3];
  AdaptiveUIntModel magnitude[kBuckets][kBandGroups];
};

// The context of the coefficient at flat index i with index k, from the values already coded.
struct Context {
  int band;
  int bucket;
  int sign_state;  // 0: no nonzero lower neighbour, 1: nearest is positive, 2: negative
};

class ContextWalker {
 public:
  ContextWalker(int rank, const Coord& box) : rank_(rank), box_(box) {
    int64_t s = 1;
    for (int a = rank - 1; a >= 0; --a) {
      stride_[a] = s;
      s *= box[a];
    }
    size_ = s;
  }
  int64_t size() const { return size_; }

  Context context(const int32_t* q, int64_t i) const {
    uint32_t near = 0, far = 0;
    int sign_state = 0;
    for (int a = rank_ - 1; a >= 0; --a) {
      if (k_[a] >= 1) {
        const int32_t v = q[i - stride_[a]];
        near += static_cast<uint32_t>(std::abs(v));
        if (sign_state == 0 && v != 0) sign_state = v > 0 ? 1 : 2;
        if (k_[a] >= 2) far += static_cast<uint32_t>(std::abs(q[i - 2 * stride_[a]]));
      }
    }
    const int band = l1_ < kBands - 1 ? static_cast<int>(l1_) : kBands - 1;
    return {band, bucket_of(2 * near + far), sign_state};
  }

  void advance() {
    for (int a = rank_ - 1; a >= 0; --a) {
      if (++k_[a] < box_[a]) {
        ++l1_;
        return;
      }
      l1_ -= k_[a] - 1;
      k_[a] = 0;
    }
  }

 private:
  int rank_;
  Coord box_;
  Coord stride_{};
  Coord k_{};
  int64_t l1_ = 0;
  int64_t size_ = 0;
};

}  // namespace

void encode_coefficients(int rank, const Coord& box, std::span<const int32_t> q, std::vector<uint8_t>* out) {
  auto models = std::make_unique<CoefficientModels>();
  BinaryRangeEncoder enc(out);
  ContextWalker walk(rank, box);
  for (int64_t i = 0; i < walk.size(); ++i, walk.advance()) {
    const Context c = walk.context(q.data(), i);
    const int32_t v = q[static_cast<size_t>(i)];
    enc.encode(models->nonzero[c.band][c.bucket], v != 0);
    if (v == 0) continue;
    enc.encode(models->negative[c.sign_state], v < 0);
    models->magnitude[c.bucket][band_group(c.band)].encode(enc, static_cast<uint32_t>(std::abs(v)) - 1);
  }
  enc.finish();
}

Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, std::span<int32_t> q) {
  auto models = std::make_unique<CoefficientModels>();
  BinaryRangeDecoder dec(in);
  ContextWalker walk(rank, box);
  for (int64_t i = 0; i < walk.size(); ++i, walk.advance()) {
    const Context c = walk.context(q.data(), i);
    if (!dec.decode(models->nonzero[c.band][c.bucket])) {
      q[static_cast<size_t>(i)] = 0;
      continue;
    }
    const bool negative = dec.decode(models->negative[c.sign_state]) != 0;
    uint32_t m = 0;
    if (!models->magnitude[c.bucket][band_group(c.band)].decode(dec, &m) || m >= 1073741823u) {
      return Status::corruption("field block coefficients: truncated or out of range at coefficient " +
                                std::to_string(i));
    }
    const int32_t mag = static_cast<int32_t>(m) + 1;
    q[static_cast<size_t>(i)] = negative ? -mag : mag;
  }
  if (dec.overrun()) return Status::corruption("field block coefficients: truncated");
  return Status::ok();
}

}  // namespace cspz::detail
