// The inverse DCT of a block from its coefficient tree (coefficient_tree.h), pruned to the
// nonzero coefficients: the transform runs from the last axis to the first, and the stage that
// has transformed axes j..rank-1 holds one slab of prod_{b >= j} N_b values per node of depth j
// (per nonzero prefix k_0..k_{j-1}), each the sum over the node's children of a cosine times
// the child's slab. A stage therefore costs (nodes of depth j + 1) * prod_{b >= j} N_b
// multiply-adds instead of the dense transform's prod(N) * K_j; on the 6-joint map (19^6
// voxels, 31,000 nonzeros) about 41 per voxel instead of 114. The first stages (small slabs)
// run on whole slabs; the last ones run on tiles of the deepest stage's positions, so that
// their intermediate values stay in cache and only the output is written at full size.
//
// Every output value is a sum of float products in a fixed order (children by ascending digit,
// starting from +0, or from the offset at the last stage), with no fused multiply-add, in every code path and on every
// machine.
#pragma once

#include <memory_resource>
#include <span>
#include <vector>

#include "codec/coefficient_tree.h"
#include "cspz/grid.h"

namespace cspz::detail {

// Buffers kept between calls, so that repeated decodes allocate only at first use. A call
// sizes each buffer once, for the largest of its uses in that call; it uses one of the two
// stage buffers (the output holds every other stage).
struct TreeInverseScratch {
  TreeInverseScratch() = default;
  // Buffers taken from `memory` (a decoder's scratch arena).
  explicit TreeInverseScratch(std::pmr::memory_resource* memory)
      : stage{std::pmr::vector<float>(memory), std::pmr::vector<float>(memory)},
        tile(memory),
        sources(memory),
        rows(memory) {}
  // What dct_inverse_tree takes from a fresh scratch's memory for a block of `shape`, at most.
  static size_t bytes_for(int rank, const Coord& shape);

  std::pmr::vector<float> stage[2];
  std::pmr::vector<float> tile;
  std::pmr::vector<const float*> sources;
  std::pmr::vector<const float*> rows;
};

// Writes offset + the block of shape `shape` (C order) whose DCT coefficients are `tree`'s,
// with line_values[i] the dequantised value of tree.values()[i], into `out`; every value is
// offset + its sum of products, summed in the order above.
// REQUIRES: tree.box()[a] <= shape[a]; line_values.size() == tree.values().size();
// out.size() == prod shape.
void dct_inverse_tree(const Coord& shape, const CoefficientTree& tree, std::span<const float> line_values, float offset,
                      std::span<float> out, TreeInverseScratch* scratch);

}  // namespace cspz::detail
