#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {
constexpr uint32_t kTop = 1u << 24;
}

void BinaryRangeEncoder::shift_low() {
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const auto carry = static_cast<uint8_t>(low_ >> 32);
    uint8_t held = cache_;
    do {
      out_->push_back(static_cast<uint8_t>(held + carry));
      held = 0xFF;
    } while (--pending_ != 0);
    cache_ = static_cast<uint8_t>(low_ >> 24);
  }
  ++pending_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void BinaryRangeEncoder::encode(AdaptiveBit& model, int bit) {
  encode_with_p0(model.p0(), bit);
  model.update(bit);
}

void BinaryRangeEncoder::encode_with_p0(uint32_t p0, int bit) {
  const uint32_t bound = (range_ >> 16) * p0;
  if (bit) {
    low_ += bound;
    range_ -= bound;
  } else {
    range_ = bound;
  }
  while (range_ < kTop) {
    range_ <<= 8;
    shift_low();
  }
}

void BinaryRangeEncoder::encode_raw(uint32_t value, int nbits) {
  for (int i = nbits - 1; i >= 0; --i) {
    range_ >>= 1;
    if ((value >> i) & 1u) low_ += range_;
    while (range_ < kTop) {
      range_ <<= 8;
      shift_low();
    }
  }
}

void BinaryRangeEncoder::finish() {
  for (int i = 0; i < 5; ++i) shift_low();
}

BinaryRangeDecoder::BinaryRangeDecoder(std::span<const uint8_t> in) : in_(in) {
  for (int i = 0; i < 5; ++i) code_ = (code_ << 8) | next_byte();
}

int BinaryRangeDecoder::decode(AdaptiveBit& model) {
  const int bit = decode_with_p0(model.p0());
  model.update(bit);
  return bit;
}

int BinaryRangeDecoder::decode_with_p0(uint32_t p0) {
  const uint32_t bound = (range_ >> 16) * p0;
  int bit;
  if (code_ < bound) {
    range_ = bound;
    bit = 0;
  } else {
    code_ -= bound;
    range_ -= bound;
    bit = 1;
  }
  while (range_ < kTop) {
    range_ <<= 8;
    code_ = (code_ << 8) | next_byte();
  }
  return bit;
}

uint32_t BinaryRangeDecoder::decode_raw(int nbits) {
  uint32_t v = 0;
  for (int i = 0; i < nbits; ++i) {
    range_ >>= 1;
    uint32_t bit = 0;
    if (code_ >= range_) {
      code_ -= range_;
      bit = 1;
    }
    v = (v << 1) | bit;
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
  }
  return v;
}

void AdaptiveUIntModel::encode(BinaryRangeEncoder& enc, uint32_t value) {
  const uint64_t v = static_cast<uint64_t>(value) + 1;
  const int length = std::bit_width(v) - 1;  // bits below the leading one
  for (int i = 0; i < length; ++i) enc.encode(length_[i], 1);
  if (length < kMaxLength) enc.encode(length_[length], 0);
  const int modelled = std::min(length, kModelledBits);
  for (int k = 0; k < modelled; ++k)
    enc.encode(mantissa_[length - 1][k], static_cast<int>((v >> (length - 1 - k)) & 1u));
  const int rest = length - modelled;
  enc.encode_raw(static_cast<uint32_t>(v & ((uint64_t{1} << rest) - 1)), rest);
}

bool AdaptiveUIntModel::decode(BinaryRangeDecoder& dec, uint32_t* value) {
  int length = 0;
  while (length < kMaxLength && dec.decode(length_[length])) ++length;
  uint64_t v = 1;
  const int modelled = std::min(length, kModelledBits);
  for (int k = 0; k < modelled; ++k) v = (v << 1) | static_cast<uint64_t>(dec.decode(mantissa_[length - 1][k]));
  const int rest = length - modelled;
  v = (v << rest) | dec.decode_raw(rest);
  *value = static_cast<uint32_t>(v - 1);
  return !dec.overrun();
}

}  // namespace cspz::detail
