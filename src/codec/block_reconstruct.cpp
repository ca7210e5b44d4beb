#include "codec/block_reconstruct.h"

#include <algorithm>

namespace cspz::detail {

size_t ReconstructScratch::bytes_for(int rank, const Coord& shape) {
  int64_t voxels = 1;
  for (int a = 0; a < rank; ++a) voxels *= shape[a];
  return static_cast<size_t>(voxels) * sizeof(float) + 64 + TreeInverseScratch::bytes_for(rank, shape);
}

void reconstruct_block(const QuantizerShape& qs, int rank, const Coord& shape, const QuantizedBlock& block,
                       std::span<float> out, ReconstructScratch* scratch) {
  switch (block.kind) {
    case BlockKind::kEmpty:
      std::fill(out.begin(), out.end(), 0.0f);
      return;
    case BlockKind::kMeanOnly:
      std::fill(out.begin(), out.end(), block.mean);
      return;
    case BlockKind::kRaw:
      std::copy(block.raw.begin(), block.raw.end(), out.begin());
      return;
    case BlockKind::kCoefficients:
      break;
  }
  const CoefficientTree& tree = block.q;
  const int64_t line_len = tree.box()[rank - 1];
  std::pmr::vector<float>& values = scratch->line_values;
  values.resize(tree.values().size());
  tree.for_each_line([&](const Coord& prefix, int32_t l) {
    Coord k = prefix;
    const std::span<const int32_t> q = tree.line(l);
    float* v = values.data() + l * line_len;
    for (k[rank - 1] = 0; k[rank - 1] < line_len; ++k[rank - 1]) {
      v[k[rank - 1]] =
          dequantized_value(q[static_cast<size_t>(k[rank - 1])], block.step, frequency_weight(qs, rank, k));
    }
  });
  dct_inverse_tree(shape, tree, values, block.mean, out, &scratch->inverse);
}

}  // namespace cspz::detail
