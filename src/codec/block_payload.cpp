#include "codec/block_payload.h"

#include <bit>
#include <cstring>
#include <string>

#include "codec/coefficient_coder.h"

namespace cspz::detail {

namespace {

void put_f32(float v, std::vector<uint8_t>* out) {
  const uint32_t u = std::bit_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(u >> (8 * i)));
}

void put_varint(uint64_t v, std::vector<uint8_t>* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<uint8_t>(v));
}

class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> b) : b_(b) {}
  bool f32(float* v) {
    if (b_.size() - pos_ < 4) return false;
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= static_cast<uint32_t>(b_[pos_ + i]) << (8 * i);
    pos_ += 4;
    *v = std::bit_cast<float>(u);
    return true;
  }
  bool varint(uint64_t* v) {
    *v = 0;
    for (int shift = 0; shift < 63; shift += 7) {
      if (pos_ >= b_.size()) return false;
      const uint8_t byte = b_[pos_++];
      *v |= static_cast<uint64_t>(byte & 0x7F) << shift;
      if ((byte & 0x80) == 0) return true;
    }
    return false;
  }
  std::span<const uint8_t> rest() const { return b_.subspan(pos_); }
  size_t remaining() const { return b_.size() - pos_; }

 private:
  std::span<const uint8_t> b_;
  size_t pos_ = 1;  // after the kind byte
};

int64_t box_voxels(int rank, const Coord& box) {
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) n *= box[a];
  return n;
}

}  // namespace

void write_block_payload(int rank, const QuantizedBlock& block, std::vector<uint8_t>* out) {
  if (block.kind == BlockKind::kEmpty) return;
  out->push_back(static_cast<uint8_t>(block.kind));
  switch (block.kind) {
    case BlockKind::kMeanOnly:
      put_f32(block.mean, out);
      break;
    case BlockKind::kCoefficients:
      put_f32(block.mean, out);
      put_f32(block.step, out);
      for (int a = 0; a < rank; ++a) put_varint(static_cast<uint64_t>(block.box[a]), out);
      encode_coefficients(block.q, out);
      break;
    case BlockKind::kRaw:
      for (float v : block.raw) put_f32(v, out);
      break;
    case BlockKind::kEmpty:
      break;
  }
}

Status read_block_payload(int rank, const Coord& shape, std::span<const uint8_t> bytes, QuantizedBlock* block,
                          std::span<uint8_t> models) {
  if (bytes.empty()) {
    block->kind = BlockKind::kEmpty;
    return Status::ok();
  }
  ByteReader r(bytes);
  const uint8_t kind = bytes[0];
  switch (kind) {
    case static_cast<uint8_t>(BlockKind::kMeanOnly):
      block->kind = BlockKind::kMeanOnly;
      if (!r.f32(&block->mean) || r.remaining() != 0)
        return Status::corruption("field block: mean-only block is not 5 bytes");
      return Status::ok();
    case static_cast<uint8_t>(BlockKind::kCoefficients): {
      block->kind = BlockKind::kCoefficients;
      if (!r.f32(&block->mean) || !r.f32(&block->step)) return Status::corruption("field block: truncated header");
      for (int a = 0; a < rank; ++a) {
        uint64_t k = 0;
        if (!r.varint(&k)) return Status::corruption("field block: truncated coefficient box");
        if (k < 1 || k > static_cast<uint64_t>(shape[a])) {
          return Status::corruption("field block: coefficient box " + std::to_string(k) + " on axis " +
                                    std::to_string(a) + " outside [1, " + std::to_string(shape[a]) + "]");
        }
        block->box[a] = static_cast<int64_t>(k);
      }
      for (int a = rank; a < kMaxRank; ++a) block->box[a] = 1;
      if (models.empty()) return decode_coefficients(rank, block->box, r.rest(), &block->q);
      return decode_coefficients(rank, block->box, r.rest(), &block->q, models);
    }
    case static_cast<uint8_t>(BlockKind::kRaw): {
      block->kind = BlockKind::kRaw;
      const int64_t n = box_voxels(rank, shape);
      if (r.remaining() != static_cast<size_t>(n) * 4)
        return Status::corruption("field block: raw block of wrong size");
      block->raw.resize(static_cast<size_t>(n));
      for (auto& v : block->raw) r.f32(&v);
      return Status::ok();
    }
    default:
      return Status::corruption("field block: unknown block kind " + std::to_string(kind));
  }
}

}  // namespace cspz::detail
