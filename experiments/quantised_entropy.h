// The Shannon entropy of a field, the measure of the paper's Figure 4 (entropy against
// resolution). The paper does not say what it histogrammed, so we state it:
//
//   s    = max |field| over free voxels
//   q(v) = round(127 * v / s), an integer in [-127, 127]: the field as 8-bit samples (255 levels)
//   H_values      = -sum_k p_k log2 p_k over the histogram of q at the free voxels
//   H_differences = the same over q(next) - q(voxel), for every pair of voxels adjacent along the
//                   last joint (the fastest axis) that are both free
//
// Both are in bits per sample. H_values measures how the values spread; H_differences measures
// what is left once a neighbour is known, which falls as the resolution rises (neighbours get
// closer), the effect a transform codec exploits.
#pragma once

#include <cstdint>

#include "cspz/field.h"

namespace cspz::experiments {

inline constexpr int kEntropyHalfLevels = 127;

struct QuantisedEntropy {
  int64_t values = 0;       // free voxels histogrammed
  int64_t differences = 0;  // free adjacent pairs histogrammed
  double value_bits = 0.0;
  double difference_bits = 0.0;
};

// REQUIRES: space.validate() is ok.
QuantisedEntropy quantised_entropy(const SampledSpace& space);

}  // namespace cspz::experiments
