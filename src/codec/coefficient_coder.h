// Entropy coding of a block's quantised coefficients with the adaptive binary range coder.
//
// The coefficients of the box [0, K_a) are visited in C order, so that the lower neighbours
// k - e_a and k - 2 e_a of a coefficient k on every axis are already known to both sides. Each
// coefficient costs a "nonzero" flag whose context is (band, neighbourhood): band = min(|k|_1,
// 12), neighbourhood = a logarithmic bucket of 2 * sum_a |q(k - e_a)| + sum_a |q(k - 2 e_a)|.
// A nonzero coefficient then codes its sign (context: the sign of the nearest nonzero lower
// neighbour along the last axes first: none, +, -) and |q| - 1 as an adaptive Elias-gamma code
// per (neighbourhood bucket, band group). Every block starts from fresh models, so any block
// decodes alone.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// Appends the coded coefficients of the dense C-order box of shape `box` to *out.
void encode_coefficients(int rank, const Coord& box, std::span<const int32_t> q, std::vector<uint8_t>* out);

// Decodes what encode_coefficients wrote for the same rank and box into q (box voxels).
// A corruption error when the input is too short or a magnitude overflows.
Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, std::span<int32_t> q);

}  // namespace cspz::detail
