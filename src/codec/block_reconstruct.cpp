#include "codec/block_reconstruct.h"

#include <algorithm>

#include "codec/dct.h"

namespace cspz::detail {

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
  if (scratch->coefs.size() < block.q.size()) scratch->coefs.resize(block.q.size());
  if (scratch->pass.size() < out.size()) scratch->pass.resize(out.size());
  const std::span<float> coefs(scratch->coefs.data(), block.q.size());
  dequantize(qs, rank, block.box, block.q, block.step, coefs);
  dct_inverse<float>(rank, shape, block.box, coefs, out, std::span<float>(scratch->pass.data(), out.size()));
  const float mean = block.mean;
  for (float& v : out) v += mean;
}

}  // namespace cspz::detail
