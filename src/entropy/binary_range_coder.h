// An adaptive binary range coder (the LZMA family's carry-propagating coder, with 16-bit coding
// probabilities) and the adaptive models it codes with. Shared by the field codec and the mask
// codec; each decides its own contexts.
//
// Invariant (encoder and decoder): range_ >= 2^24 after every symbol, so a 16-bit probability
// always splits the range into two non-empty parts.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace cspz::detail {

// The probability that the next bit is 0, learnt from the bits seen in one context. The rate
// starts fast (about 1/(n+1) after n bits, like counting) and settles at 2^-max_shift.
class AdaptiveBit {
 public:
  explicit AdaptiveBit(int max_shift = 7) : max_shift_(static_cast<uint8_t>(max_shift)) {}
  // A model that starts at P(bit = 0) = p0 / 2^16 as if it had already seen `seen` bits (so its
  // rate starts at about 1/(seen+1); 255 or more: settled at 2^-max_shift).
  // REQUIRES: p0 in [1, 65535], seen >= 0.
  AdaptiveBit(int max_shift, uint32_t p0, int seen)
      : p0_(p0 << 15), seen_(static_cast<uint8_t>(std::min(seen, 255))), max_shift_(static_cast<uint8_t>(max_shift)) {}

  // P(bit = 0) in units of 2^-16, in [1, 65535].
  uint32_t p0() const {
    const uint32_t p = p0_ >> 15;
    return p == 0 ? 1 : (p > 65535 ? 65535 : p);
  }
  void update(int bit) {
    const int shift = std::min<int>(max_shift_, std::bit_width(static_cast<unsigned>(seen_) + 1u));
    if (bit) {
      p0_ -= p0_ >> shift;
    } else {
      p0_ += ((1u << 31) - p0_) >> shift;
    }
    if (seen_ < 255) ++seen_;
  }
  // Bits seen so far, saturating at 255.
  int seen() const { return seen_; }

 private:
  uint32_t p0_ = 1u << 30;  // P(0) in units of 2^-31
  uint8_t seen_ = 0;
  uint8_t max_shift_;
};

class BinaryRangeEncoder {
 public:
  // Appends the coded bytes to *out. REQUIRES: out outlives the encoder.
  explicit BinaryRangeEncoder(std::vector<uint8_t>* out) : out_(out) {}

  void encode(AdaptiveBit& model, int bit);
  // One bit with P(bit = 0) = p0 / 2^16, from a model the caller keeps. REQUIRES: p0 in [1, 65535].
  void encode_with_p0(uint32_t p0, int bit);
  // `nbits` (0..32) equiprobable bits of `value`, most significant first.
  void encode_raw(uint32_t value, int nbits);
  // Flushes the coder's state; no symbol may follow.
  void finish();

 private:
  void shift_low();
  std::vector<uint8_t>* out_;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t pending_ = 1;  // bytes held back for a possible carry: the cache and 0xFF bytes
};

class BinaryRangeDecoder {
 public:
  // Reads from `in`; bytes past its end read as 0 and set overrun(), so corrupt input can never
  // read out of bounds. The caller decides how many symbols to decode.
  explicit BinaryRangeDecoder(std::span<const uint8_t> in);

  int decode(AdaptiveBit& model);
  // The inverse of BinaryRangeEncoder::encode_with_p0. REQUIRES: p0 in [1, 65535].
  int decode_with_p0(uint32_t p0);
  uint32_t decode_raw(int nbits);
  // True when decoding needed bytes beyond the input: the input was corrupt or truncated.
  bool overrun() const { return overrun_; }

 private:
  uint8_t next_byte() {
    if (pos_ < in_.size()) return in_[pos_++];
    // The decoder reads exactly the bytes the encoder wrote, so an intact stream reads none past
    // its end; a writer may cut up to 4 zero bytes off the flush (mixed_block_coder.cpp), read
    // back here as zeros. A fifth is an overrun.
    overrun_ = pos_ >= in_.size() + 4 || overrun_;
    ++pos_;
    return 0;
  }
  std::span<const uint8_t> in_;
  size_t pos_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  bool overrun_ = false;
};

// Non-negative integers as an Elias-gamma code on adaptive bits: the bit length in unary (one
// model per position) and the bits below the leading one (adaptive for the top `kModelledBits`
// of each length, equiprobable below). Suits magnitudes and run lengths that are mostly small.
class AdaptiveUIntModel {
 public:
  static constexpr int kMaxLength = 32;  // every uint32_t value
  static constexpr int kModelledBits = 2;

  void encode(BinaryRangeEncoder& enc, uint32_t value);
  // Returns false when the input ran out (corrupt or truncated data).
  bool decode(BinaryRangeDecoder& dec, uint32_t* value);

 private:
  AdaptiveBit length_[kMaxLength];
  AdaptiveBit mantissa_[kMaxLength][kModelledBits];
};

}  // namespace cspz::detail
