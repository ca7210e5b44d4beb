// Bisection in log space, for the rate modes that aim at a byte count: the DCT's largest step
// whose blocks fit (compressor.cpp) and tt's smallest bound whose payload fits (tt_compress.cpp).
#pragma once

#include <cmath>

#include "cspz/status.h"

namespace cspz::detail {

// Narrows [lo, hi] at geometric midpoints until hi / lo <= ratio or after max_steps, keeping
// fits(hi) true and fits(lo) false; returns the final hi. `fits(x)` returns Result<bool>; its
// first error ends the search. REQUIRES: fits(hi) and !fits(lo) on entry; 0 < lo < hi.
template <typename Fits>
Result<double> bisect_log(double lo, double hi, int max_steps, double ratio, Fits&& fits) {
  for (int i = 0; i < max_steps && hi / lo > ratio; ++i) {
    const double mid = std::sqrt(lo * hi);
    CSPZ_ASSIGN_OR_RETURN(const bool fit, fits(mid));
    if (fit) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

}  // namespace cspz::detail
