#include "codec/tt_payload.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <new>
#include <string>

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {

// The models of one core: "nonzero" in the context of the previous residual's being zero, the
// sign, and |residual| - 1 as an adaptive Elias-gamma code. Fresh for every core.
struct CoreModels {
  AdaptiveBit nonzero[2];
  AdaptiveBit negative;
  AdaptiveUIntModel magnitude;
};

struct CorrectionModels {
  AdaptiveUIntModel gap;  // index - previous index - 1 (the first: the index), in uint32 pieces
  AdaptiveBit negative;
  AdaptiveUIntModel magnitude;  // |q| - 1
};

constexpr uint32_t kGapPiece = 0xFFFFFFFFu;  // a gap piece of this value continues in the next

void put_varint(uint64_t v, std::vector<uint8_t>* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<uint8_t>(v));
}

void put_f32(float f, std::vector<uint8_t>* out) {
  const auto u = std::bit_cast<uint32_t>(f);
  for (int b = 0; b < 4; ++b) out->push_back(static_cast<uint8_t>(u >> (8 * b)));
}

// A bounds-checked reader of the header's fields.
class HeaderReader {
 public:
  explicit HeaderReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  bool u8(uint8_t* v) {
    if (pos_ >= bytes_.size()) return false;
    *v = bytes_[pos_++];
    return true;
  }
  bool f32(float* f) {
    if (bytes_.size() - pos_ < 4) return false;
    uint32_t u = 0;
    for (int b = 0; b < 4; ++b) u |= static_cast<uint32_t>(bytes_[pos_ + static_cast<size_t>(b)]) << (8 * b);
    pos_ += 4;
    *f = std::bit_cast<float>(u);
    return true;
  }
  // At most 9 bytes (63 bits).
  bool varint(uint64_t* v) {
    uint64_t r = 0;
    for (int i = 0; i < 9; ++i) {
      uint8_t b = 0;
      if (!u8(&b)) return false;
      r |= static_cast<uint64_t>(b & 0x7F) << (7 * i);
      if ((b & 0x80) == 0) {
        *v = r;
        return true;
      }
    }
    return false;
  }
  size_t pos() const { return pos_; }

 private:
  std::span<const uint8_t> bytes_;
  size_t pos_ = 0;
};

Status corrupt(const std::string& what) { return Status::corruption("tt payload: " + what); }

// REQUIRES: q nonzero, |q| <= 2^32.
void encode_signed(BinaryRangeEncoder& enc, AdaptiveBit& negative, AdaptiveUIntModel& magnitude, int64_t q) {
  enc.encode(negative, q < 0 ? 1 : 0);
  magnitude.encode(enc, static_cast<uint32_t>(std::abs(q) - 1));
}

// A nonzero integer; false when the stream ran out or |q| > max_abs.
bool decode_signed(BinaryRangeDecoder& dec, AdaptiveBit& negative, AdaptiveUIntModel& magnitude, int64_t max_abs,
                   int64_t* q) {
  const int neg = dec.decode(negative);
  uint32_t m = 0;
  if (!magnitude.decode(dec, &m) || int64_t{m} >= max_abs) return false;
  *q = neg ? -(static_cast<int64_t>(m) + 1) : static_cast<int64_t>(m) + 1;
  return true;
}

// The prediction of entry `at` of a core from the same (row, column) entry of the slices before
// it (doc/tt.md, "Payload"): 0 (order 0), the previous slice's (order 1), or the line through the
// two previous slices' (order 2). A slice without enough predecessors uses the highest order it
// has. `q` holds the core's integers in storage order up to `at`.
template <typename Int>
int64_t predict(const Int* q, int64_t at, int64_t slice_entries, int order) {
  const int64_t slice = at / slice_entries;
  const int used = static_cast<int>(std::min<int64_t>(order, slice));
  if (used == 0) return 0;
  const auto previous = static_cast<int64_t>(q[at - slice_entries]);
  if (used == 1) return previous;
  return 2 * previous - static_cast<int64_t>(q[at - 2 * slice_entries]);
}

// Codes core k's integers as residuals of predictor `order`.
void encode_core(BinaryRangeEncoder& enc, const std::vector<int32_t>& q, int64_t slice_entries, int order) {
  CoreModels m;
  int previous_zero = 0;
  for (int64_t i = 0; i < static_cast<int64_t>(q.size()); ++i) {
    const int64_t r = q[static_cast<size_t>(i)] - predict(q.data(), i, slice_entries, order);
    enc.encode(m.nonzero[previous_zero], r != 0 ? 1 : 0);
    if (r != 0) encode_signed(enc, m.negative, m.magnitude, r);
    previous_zero = r == 0 ? 1 : 0;
  }
}

// The predictor order whose coding of the core is shortest (the lowest order on a tie).
int best_order(const std::vector<int32_t>& q, int64_t slice_entries) {
  int best = 0;
  size_t best_bytes = 0;
  std::vector<uint8_t> trial;
  for (int order = 0; order <= kMaxTtPredictorOrder; ++order) {
    trial.clear();
    BinaryRangeEncoder enc(&trial);
    encode_core(enc, q, slice_entries, order);
    enc.finish();
    if (order == 0 || trial.size() < best_bytes) {
      best = order;
      best_bytes = trial.size();
    }
  }
  return best;
}

}  // namespace

int64_t TtPayloadHeader::total_core_entries() const {
  int64_t n = 0;
  for (int k = 0; k < rank; ++k) n += core_entries(k);
  return n;
}

int64_t TtPayloadHeader::multiplies_per_voxel() const {
  int64_t n = 0;
  for (int k = 0; k < rank; ++k) n += bond[k] * bond[k + 1];
  return n;
}

void write_tt_payload(const TtQuantized& q, const TtCorrections& corrections, std::vector<uint8_t>* out) {
  out->clear();
  out->push_back(static_cast<uint8_t>(q.rank));
  for (int a = 0; a < q.rank; ++a) put_varint(static_cast<uint64_t>(q.shape[a]), out);
  for (int k = 1; k < q.rank; ++k) out->push_back(static_cast<uint8_t>(q.bond[k]));
  put_f32(q.base_step, out);
  for (int k = 0; k < q.rank; ++k) out->push_back(static_cast<uint8_t>(q.exponent[k]));
  int order[kMaxRank] = {};
  for (int k = 0; k < q.rank; ++k) {
    order[k] = best_order(q.q[static_cast<size_t>(k)], int64_t{q.bond[k]} * q.bond[k + 1]);
    out->push_back(static_cast<uint8_t>(order[k]));
  }
  put_f32(corrections.step, out);
  put_varint(corrections.index.size(), out);

  std::vector<uint8_t> stream;
  BinaryRangeEncoder enc(&stream);
  for (int k = 0; k < q.rank; ++k) {
    encode_core(enc, q.q[static_cast<size_t>(k)], int64_t{q.bond[k]} * q.bond[k + 1], order[k]);
  }
  CorrectionModels c;
  int64_t previous = -1;
  for (size_t i = 0; i < corrections.index.size(); ++i) {
    uint64_t gap = static_cast<uint64_t>(corrections.index[i] - previous - 1);
    previous = corrections.index[i];
    while (gap >= kGapPiece) {
      c.gap.encode(enc, kGapPiece);
      gap -= kGapPiece;
    }
    c.gap.encode(enc, static_cast<uint32_t>(gap));
    encode_signed(enc, c.negative, c.magnitude, corrections.q[i]);
  }
  enc.finish();
  out->insert(out->end(), stream.begin(), stream.end());
}

Status read_tt_header(std::span<const uint8_t> bytes, int rank, const Coord& shape, TtPayloadHeader* h) {
  HeaderReader r(bytes);
  uint8_t stored_rank = 0;
  if (!r.u8(&stored_rank)) return corrupt("empty header");
  if (stored_rank != rank) {
    return corrupt("rank " + std::to_string(stored_rank) + " where the grid has " + std::to_string(rank));
  }
  *h = TtPayloadHeader{};
  h->rank = rank;
  int64_t voxels = 1;
  for (int a = 0; a < rank; ++a) {
    uint64_t n = 0;
    if (!r.varint(&n)) return corrupt("header cut short in the axis sizes");
    if (n != static_cast<uint64_t>(shape[a])) {
      return corrupt("axis " + std::to_string(a) + " has " + std::to_string(n) + " samples where the grid has " +
                     std::to_string(shape[a]));
    }
    h->shape[a] = shape[a];
    voxels *= shape[a];
  }
  for (int a = rank; a < kMaxRank; ++a) h->shape[a] = 1;
  h->bond[0] = 1;
  h->bond[rank] = 1;
  for (int k = 1; k < rank; ++k) {
    // The largest useful bond: no more than the unfolding's smaller side.
    int64_t left = 1, right = 1;
    for (int a = 0; a < k; ++a) left = std::min<int64_t>(left * shape[a], kMaxTtBondRank);
    for (int a = k; a < rank; ++a) right = std::min<int64_t>(right * shape[a], kMaxTtBondRank);
    const int64_t cap = std::min(left, right);
    uint8_t b = 0;
    if (!r.u8(&b)) return corrupt("header cut short in the bond ranks");
    if (b < 1 || b > cap) {
      return corrupt("bond rank r_" + std::to_string(k) + " = " + std::to_string(b) + " outside [1, " +
                     std::to_string(cap) + "]");
    }
    h->bond[k] = b;
  }
  if (!r.f32(&h->base_step)) return corrupt("header cut short at the step");
  if (!std::isfinite(h->base_step) || !(h->base_step > 0.0f)) return corrupt("step not a positive number");
  for (int k = 0; k < rank; ++k) {
    uint8_t e = 0;
    if (!r.u8(&e)) return corrupt("header cut short in the core exponents");
    h->exponent[k] = static_cast<int8_t>(e);
  }
  for (int k = 0; k < rank; ++k) {
    uint8_t order = 0;
    if (!r.u8(&order)) return corrupt("header cut short in the predictor orders");
    if (order > kMaxTtPredictorOrder) {
      return corrupt("core " + std::to_string(k) + " has predictor order " + std::to_string(order) + " (at most " +
                     std::to_string(kMaxTtPredictorOrder) + ")");
    }
    h->predictor[k] = order;
  }
  if (!r.f32(&h->correction_step)) return corrupt("header cut short at the correction step");
  if (!std::isfinite(h->correction_step) || !(h->correction_step > 0.0f)) {
    return corrupt("correction step not a positive number");
  }
  uint64_t count = 0;
  if (!r.varint(&count)) return corrupt("header cut short at the correction count");
  if (count > static_cast<uint64_t>(voxels)) {
    return corrupt(std::to_string(count) + " corrections for a grid of " + std::to_string(voxels) + " voxels");
  }
  h->corrections = static_cast<int64_t>(count);
  h->body_offset = r.pos();
  return Status::ok();
}

struct TtStreamReader::State {
  explicit State(std::span<const uint8_t> body) : dec(body) {}
  BinaryRangeDecoder dec;
  CorrectionModels c;
};

TtStreamReader::TtStreamReader(std::span<const uint8_t> bytes, const TtPayloadHeader& header) : header_(header) {
  static_assert(sizeof(State) <= sizeof(state_), "TtStreamReader's state does not fit");
  s_ = new (state_) State(bytes.subspan(header.body_offset));
  for (int a = 0; a < header.rank; ++a) voxels_ *= header.shape[a];
}

TtStreamReader::~TtStreamReader() { s_->~State(); }

Status TtStreamReader::read_cores(double* cores) {
  BinaryRangeDecoder& dec = s_->dec;
  double* out = cores;
  for (int k = 0; k < header_.rank; ++k) {
    CoreModels m;
    int previous_zero = 0;
    const int64_t n = header_.core_entries(k);
    const int64_t slice_entries = int64_t{header_.bond[k]} * header_.bond[k + 1];
    // The integers first (exact in double: |q| <= 2^30), so that the predictor reads them back.
    for (int64_t i = 0; i < n; ++i) {
      // A residual's magnitude is any uint32 + 1; the sum below is what must be in range.
      int64_t r = 0;
      if (dec.decode(m.nonzero[previous_zero]) &&
          !decode_signed(dec, m.negative, m.magnitude, int64_t{UINT32_MAX} + 1, &r)) {
        return corrupt("core " + std::to_string(k) + " cut short");
      }
      previous_zero = r == 0 ? 1 : 0;
      const int64_t q = predict(out, i, slice_entries, header_.predictor[k]) + r;
      if (q < -kMaxTtQuantum || q > kMaxTtQuantum) return corrupt("core " + std::to_string(k) + " out of range");
      out[i] = static_cast<double>(q);
    }
    if (dec.overrun()) return corrupt("cut short in core " + std::to_string(k));
    const double step = tt_core_step(header_.base_step, header_.exponent[k]);
    for (int64_t i = 0; i < n; ++i) out[i] *= step;
    out += n;
  }
  return Status::ok();
}

Status TtStreamReader::next_correction(int64_t* index_out, double* value) {
  BinaryRangeDecoder& dec = s_->dec;
  CorrectionModels& c = s_->c;
  int64_t index = previous_ + 1;
  for (;;) {
    uint32_t piece = 0;
    if (!c.gap.decode(dec, &piece)) return corrupt("cut short in the corrections");
    index += piece;
    if (index >= voxels_) return corrupt("a correction's voxel lies outside the grid");
    if (piece != kGapPiece) break;
  }
  int64_t q = 0;
  if (!decode_signed(dec, c.negative, c.magnitude, kMaxTtQuantum, &q) || dec.overrun()) {
    return corrupt("a correction cut short or out of range");
  }
  *index_out = index;
  *value = static_cast<double>(q) * static_cast<double>(header_.correction_step);
  previous_ = index;
  return Status::ok();
}

Status read_tt_body(std::span<const uint8_t> bytes, const TtPayloadHeader& h, double* cores, int64_t* correction_index,
                    double* correction_value) {
  TtStreamReader reader(bytes, h);
  CSPZ_RETURN_IF_ERROR(reader.read_cores(cores));
  for (int64_t i = 0; i < h.corrections; ++i) {
    CSPZ_RETURN_IF_ERROR(reader.next_correction(&correction_index[i], &correction_value[i]));
  }
  return Status::ok();
}

TtView tt_view_of(const TtPayloadHeader& h, const double* cores, std::span<const int64_t> correction_index,
                  std::span<const double> correction_value) {
  TtView v;
  v.rank = h.rank;
  v.shape = h.shape;
  for (int k = 0; k <= h.rank; ++k) v.bond[k] = h.bond[k];
  const double* p = cores;
  for (int k = 0; k < h.rank; ++k) {
    v.cores[k] = p;
    p += h.core_entries(k);
  }
  v.correction_index = correction_index;
  v.correction_value = correction_value;
  return v;
}

TtView TtDecoded::view() const { return tt_view_of(header, cores.data(), correction_index, correction_value); }

Status decode_tt_payload(std::span<const uint8_t> bytes, int rank, const Coord& shape, TtDecoded* out) {
  if (bytes.empty()) return corrupt("empty");
  CSPZ_RETURN_IF_ERROR(read_tt_header(bytes, rank, shape, &out->header));
  out->cores.resize(static_cast<size_t>(out->header.total_core_entries()));
  out->correction_index.resize(static_cast<size_t>(out->header.corrections));
  out->correction_value.resize(out->correction_index.size());
  return read_tt_body(bytes, out->header, out->cores.data(), out->correction_index.data(),
                      out->correction_value.data());
}

}  // namespace cspz::detail
