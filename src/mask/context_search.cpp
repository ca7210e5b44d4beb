#include "mask/context_search.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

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

constexpr int64_t kSearchWork = int64_t{50} << 20;

int used_contexts(const std::vector<uint64_t>& counts) {
  int used = 0;
  for (size_t c = 0; c + 1 < counts.size(); c += 2) used += (counts[c] + counts[c + 1]) > 0;
  return used;
}

// The sampled voxels, one bit column per candidate offset (bit i of a column's words: sample
// voxel i), so that scoring a candidate reads its column and the labels in order.
class SampleColumns {
 public:
  SampleColumns(size_t candidates, size_t samples)
      : words_((samples + 63) / 64),
        value_(candidates * words_, 0),
        missing_(candidates * words_, 0),
        fallback_(words_, 0),
        has_fallback_(words_, 0) {}

  size_t words() const { return words_; }
  void set(size_t j, size_t i, bool neighbour_missing, bool neighbour) {
    if (neighbour_missing) missing_[j * words_ + i / 64] |= uint64_t{1} << (i % 64);
    if (neighbour) value_[j * words_ + i / 64] |= uint64_t{1} << (i % 64);
  }
  // Word w of what candidate j's neighbours read: a missing one reads the fallback, the value of
  // the first offset taken so far whose neighbour is not missing (0 until there is one), as the
  // walk does with the template's order.
  uint64_t read(size_t j, size_t w) const {
    const uint64_t m = missing_[j * words_ + w];
    return (value_[j * words_ + w] & ~m) | (fallback_[w] & m);
  }
  // Candidate j was taken: where a sample has no fallback yet and j's neighbour is there, it
  // becomes the fallback.
  void take(size_t j) {
    for (size_t w = 0; w < words_; ++w) {
      const uint64_t present = ~missing_[j * words_ + w] & ~has_fallback_[w];
      fallback_[w] |= value_[j * words_ + w] & present;
      has_fallback_[w] |= present;
    }
  }

 private:
  size_t words_;
  std::vector<uint64_t> value_, missing_;  // candidate-major
  std::vector<uint64_t> fallback_, has_fallback_;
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

int64_t MaskBlockSample::coded_voxels() const {
  if (cells == nullptr) return static_cast<int64_t>(voxels.size());
  return std::count(cells->coded.begin(), cells->coded.end(), uint8_t{1});
}

MaskContextTemplate choose_mask_context_template(int rank, std::span<const MaskBlockSample> blocks, int offsets_cap,
                                                 int64_t max_sampled_voxels) {
  const std::vector<MaskOffset> pool = mask_offset_candidates(rank);
  int64_t total = 0;
  int64_t largest = 1;
  for (const MaskBlockSample& b : blocks) {
    const int64_t coded = b.coded_voxels();
    total += coded;
    largest = std::max<int64_t>(largest, coded);
  }
  const int max_offsets = std::min(offsets_cap, mask_template_limit(largest));
  // The search costs about (sample size) x (pool size) per added offset: keep that bounded.
  const int64_t budget =
      std::max<int64_t>(20000, std::min<int64_t>(max_sampled_voxels, kSearchWork / static_cast<int64_t>(pool.size())));
  const int64_t step = std::max<int64_t>(1, (total + budget - 1) / budget);

  // Every step-th coded voxel, counted over the blocks in order.
  std::vector<uint8_t> bits;  // of the sampled voxels
  int64_t seen = 0;
  for (const MaskBlockSample& b : blocks) {
    for (int64_t v = 0; v < static_cast<int64_t>(b.voxels.size()); ++v) {
      if (b.coded(v) && seen++ % step == 0) bits.push_back(b.voxels[static_cast<size_t>(v)]);
    }
  }
  const size_t n = bits.size();
  SampleColumns columns(pool.size(), n);
  seen = 0;
  size_t i = 0;
  for (const MaskBlockSample& b : blocks) {
    for (int64_t v = 0; v < static_cast<int64_t>(b.voxels.size()); ++v) {
      if (!b.coded(v) || seen++ % step != 0) continue;
      Coord c{};
      int64_t rest = v;
      for (int a = rank - 1; a >= 0; --a) {
        c[a] = rest % b.shape[a];
        rest /= b.shape[a];
      }
      for (size_t j = 0; j < pool.size(); ++j) {
        if (b.cells != nullptr) {
          const uint8_t n = b.cells->comb[b.cells->tiles->neighbour(c, pool[j])];
          columns.set(j, i, n == kCellMissing, n == 1);
        } else {
          const int64_t delta = mask_neighbour_delta(pool[j], c, b.shape, rank);
          columns.set(j, i, delta == 0, delta != 0 && b.voxels[static_cast<size_t>(v + delta)] != 0);
        }
      }
      ++i;
    }
  }

  MaskContextTemplate tmpl;
  tmpl.rank = rank;
  // Invariant: context_id[i] is a dense label of sample i's context under tmpl.offsets, and
  // there are `ids` labels; counts[2 c + bit] counts the samples of label c.
  std::vector<uint32_t> context_id(n, 0);
  uint32_t ids = 1;
  std::vector<bool> taken(pool.size(), false);
  const std::vector<double> nlogn = n_log2_n_table(n + 1);
  std::vector<uint64_t> counts(2, 0);
  for (uint8_t bit : bits) ++counts[bit];
  double bits_now = conditional_bits(counts, nlogn);
  int used_now = used_contexts(counts);
  const double scale = static_cast<double>(step) / 8.0;  // sample bits -> section bytes
  // A candidate's counts: c[4 label + 2 neighbour + bit]. The samples whose neighbour is 1 are
  // counted; the others are the label's counts less those.
  std::vector<uint64_t> c;
  const auto count_candidate = [&](size_t j) {
    c.assign(size_t{4} * ids, 0);
    for (size_t w = 0; w < columns.words(); ++w) {
      for (uint64_t ones = columns.read(j, w); ones != 0; ones &= ones - 1) {
        const size_t s = 64 * w + static_cast<size_t>(std::countr_zero(ones));
        ++c[4 * size_t{context_id[s]} + 2 + bits[s]];
      }
    }
    for (size_t l = 0; l < ids; ++l) {
      c[4 * l] = counts[2 * l] - c[4 * l + 2];
      c[4 * l + 1] = counts[2 * l + 1] - c[4 * l + 3];
    }
  };
  bool primary_done = false;
  while (static_cast<int>(tmpl.offsets.size()) < max_offsets) {
    double best_bits = bits_now;
    int best_used = used_now;
    int best = -1;
    for (size_t j = 0; j < pool.size(); ++j) {
      if (taken[j]) continue;
      count_candidate(j);
      const double cand_bits = conditional_bits(c, nlogn);
      if (cand_bits < best_bits) {
        best_bits = cand_bits;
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
    // Relabel: label l with neighbour bit b becomes the dense label of 2 l + b.
    std::vector<uint32_t> relabel(size_t{2} * ids, UINT32_MAX);
    uint32_t next = 0;
    std::vector<uint64_t> new_counts;
    for (size_t w = 0; w < columns.words(); ++w) {
      const uint64_t word = columns.read(j, w);
      for (size_t s = 64 * w; s < std::min(n, 64 * w + 64); ++s) {
        uint32_t& label = relabel[2 * size_t{context_id[s]} + ((word >> (s % 64)) & 1)];
        if (label == UINT32_MAX) {
          label = next++;
          new_counts.resize(2 * size_t{next}, 0);
        }
        context_id[s] = label;
        ++new_counts[2 * size_t{label} + bits[s]];
      }
    }
    columns.take(j);
    ids = next;
    counts = std::move(new_counts);
    bits_now = best_bits;
    used_now = best_used;
  }
  return tmpl;
}

}  // namespace cspz::detail
