// Entropy coding of a block's quantised coefficients with the adaptive binary range coder.
//
// A significance tree over the box [0, K_a): level d < rank - 1 has one entry per prefix
// (k_0..k_d), nonzero when any coefficient with that prefix is; the last level is the
// coefficients. The walk is depth first in C order and codes a level's entries only below a
// nonzero parent, so empty regions of the box cost one flag high up. Each flag's context is
// (level, band = min(|prefix|_1, 12), near bucket, far bucket): near/far = logarithmic buckets
// of the sum over axes a <= d of the largest |q| under the entries prefix - e_a and
// prefix - 2 e_a (distance 2 matters: smooth even/odd factors leave every other frequency
// empty). A nonzero coefficient codes its sign (context: the signs of the first nonzero near
// and far neighbours) and |q| - 1 as an adaptive Elias-gamma code per (bucket of near + 2 far,
// band group). Every block starts from fresh models, so any block decodes alone.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/coefficient_tree.h"
#include "cspz/grid.h"
#include "cspz/status.h"

namespace cspz::detail {

// Appends the coded coefficients of `tree` to *out.
void encode_coefficients(const CoefficientTree& tree, std::vector<uint8_t>* out);

// Decodes what encode_coefficients wrote for a tree of the same rank and box into *tree.
// A corruption error when the input is too short or a magnitude overflows.
Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, CoefficientTree* tree);

}  // namespace cspz::detail
