// Entropy coding of a block's quantised coefficients with the adaptive binary range coder.
//
// A significance tree over the box [0, K_a) (coefficient_tree.h): level d < rank - 1 has one
// flag per prefix (k_0..k_d), set when any coefficient with that prefix is nonzero; the last
// level is the coefficients. The walk is depth first in C order and codes a level's entries
// only below a set flag, so empty regions of the box cost one flag high up.
//
// Mirrors. Fields over joints that play similar roles are nearly symmetric under swapping two
// axes, and so are their DCT coefficients (on the inchworm maps q(k) = q(k with k_0, k_1
// swapped) for 99.9% of the nonzero coefficients). An entry whose index has k_a > k_{a+1} for
// some a has a mirror, the entry with those two digits swapped (the first such a), which
// precedes it in C order and is therefore known to both sides. A flag with a mirror is coded
// in the context of the mirror's flag; a coefficient with a nonzero mirror m first codes
// "q == m" (context: a, bucket of |m|), and when not, "q == 0", "sign differs from m's" and
// then |q| - 1 (other sign) or "|q| > |m|" and the distance ||q| - |m|| - 1, per bucket of |m|.
// The stream's first (equiprobable) bit says whether mirrors are used: the encoder codes the
// block both ways and keeps the shorter, since they cost a little on fields without symmetry.
//
// Without a mirror (or against an empty one), a flag's context is (level, band, near bucket,
// far bucket): band = min(|prefix|_1, 12) for tree flags, and |k|_1 up to 11 then 12 + its
// parity for coefficients (smooth symmetric fields leave every odd |k|_1 empty); near/far =
// logarithmic buckets of the sum over axes of the largest |q| under the entries one and two
// steps back along each axis. A nonzero coefficient then codes its sign (context: the signs of
// the first nonzero near and far neighbours) and |q| - 1 as an adaptive Elias-gamma code per
// (bucket of near + 2 far, band group). Every block starts from fresh models, so any block
// decodes alone.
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

// The memory decode_coefficients keeps its adaptive models in (8-byte aligned).
size_t coefficient_models_bytes();

// Decodes what encode_coefficients wrote for a tree of the same rank and box into *tree, with
// its models in `models` (coefficient_models_bytes(), 8-byte aligned; set afresh, so it need not
// be initialised). Allocates nothing beyond what the tree's arrays take.
// A corruption error when the input is too short or a magnitude overflows.
Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, CoefficientTree* tree,
                           std::span<uint8_t> models);
// The same with models of its own (allocated for the call).
Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, CoefficientTree* tree);

}  // namespace cspz::detail
