#include "mask/context_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>

namespace cspz::detail {

namespace {

// n log2 n for n = 0 .. size-1 (0 at n = 0).
std::vector<double> n_log2_n_table(size_t size) {
  std::vector<double> t(size, 0.0);
  for (size_t n = 2; n < size; ++n) t[n] = static_cast<double>(n) * std::log2(static_cast<double>(n));
  return t;
}

// Bits spent coding the samples with a static model per context (counts[2c + bit]):
// sum over contexts of (n0 + n1) log2(n0 + n1) - n0 log2 n0 - n1 log2 n1.
// REQUIRES: every count and pair sum is below nlogn.size().
double conditional_bits(const std::vector<uint64_t>& counts, const std::vector<double>& nlogn) {
  double bits = 0;
  for (size_t c = 0; c + 1 < counts.size(); c += 2) {
    if (counts[c] == 0 || counts[c + 1] == 0) continue;
    bits += nlogn[counts[c] + counts[c + 1]] - nlogn[counts[c]] - nlogn[counts[c + 1]];
  }
  return bits;
}

constexpr int64_t kSearchWork = int64_t{200} << 20;

int used_contexts(const std::vector<uint64_t>& counts) {
  int used = 0;
  for (size_t c = 0; c + 1 < counts.size(); c += 2) used += (counts[c] + counts[c + 1]) > 0;
  return used;
}

// A sampled voxel: its bit and the bits of every candidate neighbour.
struct SampledVoxel {
  std::vector<uint64_t> neighbours;  // bit j = candidate j (0 where missing)
  std::vector<uint64_t> missing;     // bit j: candidate j's neighbour is missing
  int bit = 0;
  // The value a missing neighbour reads: that of the first offset taken so far whose neighbour
  // is not missing (0 until there is one), as the walk does with the template's order.
  uint32_t fallback = 0;
  bool has_fallback = false;
};

}  // namespace

std::vector<MaskOffset> mask_offset_candidates(int rank) {
  std::vector<MaskOffset> out;
  const int max_nonzero = rank <= 7 ? rank : 4;
  int64_t combos = 1;
  for (int a = 0; a < rank; ++a) combos *= 3;
  for (int64_t t = 0; t < combos; ++t) {
    MaskOffset o{};
    int64_t rest = t;
    int nonzero = 0;
    for (int a = rank - 1; a >= 0; --a) {
      o[a] = static_cast<int8_t>(rest % 3 - 1);
      rest /= 3;
      nonzero += o[a] != 0;
    }
    if (nonzero <= max_nonzero && mask_offset_is_causal(o, rank)) out.push_back(o);
  }
  for (int a = 0; a < rank; ++a) {
    MaskOffset o{};
    o[a] = -2;
    out.push_back(o);
  }
  return out;
}

int mask_template_limit(int64_t block_voxels) {
  return std::min(kMaskTemplateMax,
                  static_cast<int>(std::bit_width(static_cast<uint64_t>(std::max<int64_t>(1, block_voxels)))) + 2);
}

MaskContextTemplate choose_mask_context_template(int rank, std::span<const MaskBlockSample> blocks,
                                                 int64_t max_sampled_voxels) {
  const std::vector<MaskOffset> pool = mask_offset_candidates(rank);
  const size_t words = (pool.size() + 63) / 64;
  int64_t total = 0;
  int64_t largest = 1;
  for (const MaskBlockSample& b : blocks) {
    total += static_cast<int64_t>(b.voxels.size());
    largest = std::max<int64_t>(largest, static_cast<int64_t>(b.voxels.size()));
  }
  const int max_offsets = mask_template_limit(largest);
  // The search costs about (sample size) x (pool size) per added offset: keep that bounded.
  const int64_t budget =
      std::max<int64_t>(20000, std::min<int64_t>(max_sampled_voxels, kSearchWork / static_cast<int64_t>(pool.size())));
  const int64_t step = std::max<int64_t>(1, (total + budget - 1) / budget);

  std::vector<SampledVoxel> sample;
  int64_t seen = 0;
  for (const MaskBlockSample& b : blocks) {
    for (int64_t v = 0; v < static_cast<int64_t>(b.voxels.size()); ++v, ++seen) {
      if (seen % step != 0) continue;
      Coord c{};
      int64_t rest = v;
      for (int a = rank - 1; a >= 0; --a) {
        c[a] = rest % b.shape[a];
        rest /= b.shape[a];
      }
      SampledVoxel sv;
      sv.bit = b.voxels[static_cast<size_t>(v)];
      sv.neighbours.assign(words, 0);
      sv.missing.assign(words, 0);
      for (size_t j = 0; j < pool.size(); ++j) {
        const int64_t delta = mask_neighbour_delta(pool[j], c, b.shape, rank);
        if (delta == 0) sv.missing[j / 64] |= uint64_t{1} << (j % 64);
        if (delta != 0 && b.voxels[static_cast<size_t>(v + delta)]) sv.neighbours[j / 64] |= uint64_t{1} << (j % 64);
      }
      sample.push_back(std::move(sv));
    }
  }

  MaskContextTemplate tmpl;
  tmpl.rank = rank;
  // Invariant: context_id[i] is a dense label of sample i's context under tmpl.offsets, and
  // there are `ids` labels.
  std::vector<uint32_t> context_id(sample.size(), 0);
  uint32_t ids = 1;
  std::vector<bool> taken(pool.size(), false);
  const std::vector<double> nlogn = n_log2_n_table(sample.size() + 1);
  std::vector<uint64_t> counts(2, 0);
  for (const SampledVoxel& sv : sample) ++counts[static_cast<size_t>(sv.bit)];
  double bits_now = conditional_bits(counts, nlogn);
  int used_now = used_contexts(counts);
  const double scale = static_cast<double>(step) / 8.0;  // sample bits -> section bytes
  auto is_missing = [&](size_t i, size_t j) { return ((sample[i].missing[j / 64] >> (j % 64)) & 1u) != 0; };
  auto neighbour_bit = [&](size_t i, size_t j) {
    return is_missing(i, j) ? sample[i].fallback
                            : static_cast<uint32_t>((sample[i].neighbours[j / 64] >> (j % 64)) & 1u);
  };
  bool primary_done = false;
  while (static_cast<int>(tmpl.offsets.size()) < max_offsets) {
    double best_bits = bits_now;
    int best_used = used_now;
    int best = -1;
    for (size_t j = 0; j < pool.size(); ++j) {
      if (taken[j]) continue;
      std::vector<uint64_t> c(size_t{4} * ids, 0);
      for (size_t i = 0; i < sample.size(); ++i)
        ++c[4 * size_t{context_id[i]} + 2 * neighbour_bit(i, j) + static_cast<size_t>(sample[i].bit)];
      const double bits = conditional_bits(c, nlogn);
      if (bits < best_bits) {
        best_bits = bits;
        best_used = used_contexts(c);
        best = static_cast<int>(j);
      }
    }
    if (best < 0) break;
    // A primary offset must pay for the prior bytes of the contexts it adds (one byte each,
    // about 4/3 of that once base64-coded in JSON); secondary contexts store nothing.
    if (!primary_done && (bits_now - best_bits) * scale <= (best_used - used_now) * 4.0 / 3.0) primary_done = true;
    if (!primary_done && tmpl.primary == kMaskPrimaryMax) primary_done = true;
    // A secondary offset must pay for its text in the metadata, about 2 bytes per axis.
    if (primary_done && (bits_now - best_bits) * scale <= 2.0 * rank + 3.0) break;
    const auto j = static_cast<size_t>(best);
    taken[j] = true;
    tmpl.offsets.push_back(pool[j]);
    if (!primary_done) tmpl.primary = static_cast<int>(tmpl.offsets.size());
    std::unordered_map<uint32_t, uint32_t> relabel;
    for (size_t i = 0; i < sample.size(); ++i) {
      const uint32_t key = 2 * context_id[i] + neighbour_bit(i, j);
      context_id[i] = relabel.try_emplace(key, static_cast<uint32_t>(relabel.size())).first->second;
      if (!sample[i].has_fallback && !is_missing(i, j)) {
        sample[i].fallback = neighbour_bit(i, j);
        sample[i].has_fallback = true;
      }
    }
    ids = static_cast<uint32_t>(relabel.size());
    bits_now = best_bits;
    used_now = best_used;
  }
  return tmpl;
}

}  // namespace cspz::detail
