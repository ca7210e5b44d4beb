// The bytes of a "tt" field block (doc/tt.md, "Payload"): a header, then one range-coded stream
// with the quantised cores and the sparse corrections.
//
//   u8       rank d (must equal the grid's)
//   varint   n_0 .. n_{d-1} (LEB128; must equal the grid's shape)
//   u8       r_1 .. r_{d-1} (1 .. min(64, prod n_<=k, prod n_>k))
//   f32      base step (finite, > 0)
//   i8       e_0 .. e_{d-1}: core k's step is base * 2^(e_k / 4)
//   u8       p_0 .. p_{d-1}: core k's predictor order along its slices (0, 1 or 2)
//   f32      correction step (finite, > 0)
//   varint   correction count (at most the grid's voxels)
//   ...      range-coded stream to the end
//
// An empty payload is a grid without a free voxel: every voxel decodes to 0.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/tt_quantize.h"
#include "cspz/status.h"

namespace cspz::detail {

// The highest predictor order of a core's integers along its slices.
inline constexpr int kMaxTtPredictorOrder = 2;

struct TtPayloadHeader {
  int rank = 0;
  Coord shape{};
  int bond[kMaxRank + 1] = {};
  float base_step = 0.0f;
  int8_t exponent[kMaxRank] = {};
  uint8_t predictor[kMaxRank] = {};
  float correction_step = 0.0f;
  int64_t corrections = 0;
  size_t body_offset = 0;  // where the range-coded stream starts

  // Doubles in core k, and in all cores.
  int64_t core_entries(int k) const { return shape[k] * bond[k] * bond[k + 1]; }
  int64_t total_core_entries() const;
  // Multiplies per voxel of a point evaluation: sum_k r_k r_{k+1}.
  int64_t multiplies_per_voxel() const;
};

// The sparse corrections of one payload, in ascending voxel order. Invariant: index strictly
// ascending, q nonzero with |q| <= kMaxTtQuantum.
struct TtCorrections {
  float step = 1.0f;
  std::vector<int64_t> index;
  std::vector<int32_t> q;
};

// Replaces *out with the payload. REQUIRES: q's bonds within the limits above, corrections valid.
void write_tt_payload(const TtQuantized& q, const TtCorrections& corrections, std::vector<uint8_t>* out);

// Parses and checks the header against the grid the caller holds (rank, shape). kCorruption,
// naming what is wrong, for anything a writer would not produce. REQUIRES: bytes non-empty.
Status read_tt_header(std::span<const uint8_t> bytes, int rank, const Coord& shape, TtPayloadHeader* header);

// The range-coded stream after the header, read in order: the cores, then the corrections one
// by one (so that a whole-grid decode needs no memory for them). Allocates nothing.
class TtStreamReader {
 public:
  // REQUIRES: header came from read_tt_header(bytes, ...); both outlive the reader.
  TtStreamReader(std::span<const uint8_t> bytes, const TtPayloadHeader& header);
  ~TtStreamReader();
  TtStreamReader(const TtStreamReader&) = delete;
  TtStreamReader& operator=(const TtStreamReader&) = delete;
  // The dequantised cores, concatenated in core order: header.total_core_entries() doubles.
  Status read_cores(double* cores);
  // The next correction (call header.corrections times, after read_cores).
  Status next_correction(int64_t* index, double* value);

 private:
  struct State;
  const TtPayloadHeader& header_;
  alignas(8) unsigned char state_[2048];  // State, placed here (no allocation)
  State* s_;
  int64_t previous_ = -1;
  int64_t voxels_ = 1;
};

// Decodes the stream: the dequantised cores, concatenated in core order (total_core_entries()
// doubles), and the corrections (header.corrections entries each). Allocates nothing. kCorruption
// when the stream is cut short or holds values a writer would not produce.
Status read_tt_body(std::span<const uint8_t> bytes, const TtPayloadHeader& header, double* cores,
                    int64_t* correction_index, double* correction_value);

// A decoded payload that owns its memory.
struct TtDecoded {
  TtPayloadHeader header;
  std::vector<double> cores;
  std::vector<int64_t> correction_index;
  std::vector<double> correction_value;
  // REQUIRES: *this outlives the view and is not modified meanwhile.
  TtView view() const;
};

// read_tt_header + read_tt_body into vectors (sized from the checked header).
Status decode_tt_payload(std::span<const uint8_t> bytes, int rank, const Coord& shape, TtDecoded* out);

// A view of cores concatenated as read_tt_body writes them, with the given corrections.
TtView tt_view_of(const TtPayloadHeader& header, const double* cores, std::span<const int64_t> correction_index,
                  std::span<const double> correction_value);

}  // namespace cspz::detail
