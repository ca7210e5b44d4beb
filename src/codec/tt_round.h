// TT rounding (doc/tt.md, "Rank candidates"): the TT of lower bond ranks that TT-SVD would give
// for the full grid a TT represents, computed on the cores alone (a right-to-left QR sweep,
// then a left-to-right sweep of truncated SVDs), so trying several ranks costs one TT-SVD of
// the grid.
#pragma once

#include "codec/tt_decompose.h"

namespace cspz::detail {

// Drops, at every bond, the singular values of the TT's unfolding at or below `drop_below`
// (keeping at least one and at most max_bond). The result's cores 0..d-2 are left-orthonormal.
// REQUIRES: tt.rank >= 1 and its cores consistent with its bonds.
TtCores tt_round(const TtCores& tt, double drop_below, int max_bond = kMaxTtBondRank);

}  // namespace cspz::detail
