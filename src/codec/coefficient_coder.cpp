#include "codec/coefficient_coder.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {

constexpr int kBands = 14;  // |k|_1 up to 11, then 12 + its parity
constexpr int kBuckets = 9;
constexpr int kBandGroups = 3;
constexpr int kPairBuckets = 6;
constexpr int kSlabBands = 13;
constexpr int kMirrorAxes = 4;  // swaps (a, a + 1) with a < 3 have their own models; the rest share

int bucket_of(uint32_t v) {
  if (v <= 2) return static_cast<int>(v);
  const int b = std::bit_width(v - 1) + 1;
  return b < kBuckets - 1 ? b : kBuckets - 1;
}

int band_group(int band) { return band < 4 ? 0 : (band < 8 ? 1 : 2); }

constexpr uint32_t kMaxMagnitude = 1073741823u;  // the quantiser's bound on |q|

struct CoefficientModels {
  // Tree flags: without a mirror (level, band, near, far), with one (level, mirror flag, near).
  AdaptiveBit slab[kMaxRank][kSlabBands][kPairBuckets][kPairBuckets];
  AdaptiveBit slab_mirror[kMaxRank][2][3];
  // Coefficients without a mirror, or against an empty one.
  AdaptiveBit nonzero[kBands][kPairBuckets][kPairBuckets];
  AdaptiveBit nonzero_mirror0[kBands][2][kPairBuckets];
  AdaptiveBit negative[3][3];
  AdaptiveUIntModel magnitude[kBuckets][kBandGroups];
  // Coefficients against a nonzero mirror m, by the bucket of |m|.
  AdaptiveBit mirror_equal[kMirrorAxes][kBuckets];
  AdaptiveBit mirror_zero[kBuckets];
  AdaptiveBit mirror_flipped[kBuckets];
  AdaptiveUIntModel magnitude_mirror[kBuckets];  // |q| - 1 when the sign differs
  AdaptiveBit mirror_above[kBuckets];
  AdaptiveUIntModel mirror_delta[2][kBuckets];  // above: |q| - |m| - 1; below: |m| - |q| - 1
};

class EncodeSide {
 public:
  explicit EncodeSide(BinaryRangeEncoder* enc) : enc_(*enc) {}
  int bit(AdaptiveBit& m, int value) {
    enc_.encode(m, value);
    return value;
  }
  uint32_t uint(AdaptiveUIntModel& m, uint32_t value) {
    m.encode(enc_, value);
    return value;
  }
  bool failed() const { return false; }
  void fail() {}

 private:
  BinaryRangeEncoder& enc_;
};

class DecodeSide {
 public:
  explicit DecodeSide(BinaryRangeDecoder* dec) : dec_(*dec) {}
  int bit(AdaptiveBit& m, int) { return dec_.decode(m); }
  uint32_t uint(AdaptiveUIntModel& m, uint32_t) {
    uint32_t v = 0;
    if (!m.decode(dec_, &v) || v >= kMaxMagnitude) failed_ = true;
    return failed_ ? 0 : v;
  }
  bool failed() const { return failed_ || dec_.overrun(); }
  void fail() { failed_ = true; }

 private:
  BinaryRangeDecoder& dec_;
  bool failed_ = false;
};

// The walk over the significance tree (coefficient_tree.h): at each node of depth d < rank - 1
// one flag per digit k_d says whether the child prefix holds a nonzero coefficient; at a line
// the coefficients themselves are coded. Children are visited depth first in C order and only
// below a nonzero flag. The same walk encodes (tree complete beforehand) and decodes (tree
// grown as it goes).
//
// Contexts need the entries one and two steps back along every axis: for the node of prefix p
// at depth d, back[a][s - 1] is the node of depth d whose prefix is p - s e_a (a < d), or -1.
// Every such prefix precedes p in C order, so its subtree is complete when p is visited.
template <typename Side>
class TreeWalk {
 public:
  TreeWalk(CoefficientTree& tree, Side& side, bool mirrors)
      : tree_(tree), rank_(tree.rank()), box_(tree.box()), side_(side), mirrors_(mirrors) {}

  void run(CoefficientModels& m) {
    models_ = &m;
    Back back;
    for (auto& b : back) b = {-1, -1};
    tree_.set_max_abs(0, 0, visit(0, 0, back));
  }

 private:
  using Back = std::array<std::array<int32_t, 2>, kMaxRank>;

  // Codes what lies below `node` (depth d); returns its largest |q|.
  uint32_t visit(int d, int32_t node, const Back& back) {
    if (side_.failed()) return 0;
    path_[d] = node;
    if (d >= rank_ - 1 || d >= kMaxRank - 1) return code_line(node, back);
    uint32_t largest = 0;
    Back child_back{};
    // The mirrors of the children: below the parent prefix with two adjacent digits swapped
    // (the first a with k_a > k_{a+1}, a + 1 < d), or else the child with digits d - 1 and d
    // swapped when k_{d-1} > k.
    int mirror_axis = -1;
    int32_t mirror_parent = -1;
    for (int a = 0; mirrors_ && a + 1 < d && mirror_axis < 0; ++a) {
      if (k_[a] > k_[a + 1]) {
        mirror_axis = a;
        mirror_parent = swapped_node(a, d);
      }
    }
    // The nodes one and two steps back along the axes before d that exist (a missing one adds
    // nothing to the sums below), and |prefix|_1.
    int32_t near_nodes[kMaxRank] = {}, far_nodes[kMaxRank] = {};
    int near_count = 0, far_count = 0;
    int64_t prefix_l1 = 0;
    for (int a = 0; a < d; ++a) {
      prefix_l1 += k_[a];
      if (back[a][0] >= 0) near_nodes[near_count++] = back[a][0];
      if (back[a][1] >= 0) far_nodes[far_count++] = back[a][1];
    }
    for (int64_t k = 0; k < box_[d]; ++k) {
      k_[d] = k;
      int mirror = 0;  // 0: no mirror, 1: the mirror is empty, 2: it holds a nonzero coefficient
      if (mirror_axis >= 0) {
        mirror = tree_.child(d, mirror_parent, k) >= 0 ? 2 : 1;
      } else if (mirrors_ && d >= 1 && k_[d - 1] > k) {
        const int32_t m = k_[d - 1] < box_[d] ? tree_.child(d, tree_.child(d - 1, path_[d - 1], k), k_[d - 1]) : -1;
        mirror = m >= 0 ? 2 : 1;
      }
      // Invariant: the entries k - e_a (a <= d) of this depth are complete.
      uint32_t near = 0, far = 0;
      if (k >= 1) near += tree_.max_abs(d + 1, tree_.child(d, node, k - 1));
      if (k >= 2) far += tree_.max_abs(d + 1, tree_.child(d, node, k - 2));
      for (int i = 0; i < near_count; ++i) near += tree_.max_abs(d + 1, tree_.child(d, near_nodes[i], k));
      for (int i = 0; i < far_count; ++i) far += tree_.max_abs(d + 1, tree_.child(d, far_nodes[i], k));
      const int64_t l1 = prefix_l1 + k;
      const int band = static_cast<int>(std::min<int64_t>(l1, kSlabBands - 1));
      const int bn = std::min(bucket_of(near), kPairBuckets - 1), bf = std::min(bucket_of(far), kPairBuckets - 1);
      int32_t c = tree_.child(d, node, k);
      AdaptiveBit& flag =
          mirror == 0 ? models_->slab[d][band][bn][bf] : models_->slab_mirror[d][mirror - 1][std::min(bn, 2)];
      const int f = side_.bit(flag, c >= 0);
      if (!f) continue;
      if (c < 0) c = tree_.add_child(d, node, k);
      for (int a = 0; a < d; ++a) {
        child_back[a] = {tree_.child(d, back[a][0], k), tree_.child(d, back[a][1], k)};
      }
      child_back[d] = {k >= 1 ? tree_.child(d, node, k - 1) : -1, k >= 2 ? tree_.child(d, node, k - 2) : -1};
      const uint32_t m = visit(d + 1, c, child_back);
      tree_.set_max_abs(d + 1, c, m);
      largest = std::max(largest, m);
      if (side_.failed()) return 0;
    }
    return largest;
  }

  // The node of depth `depth` whose prefix is the current k_0..k_{depth-1} with digits a and
  // a + 1 swapped (it precedes in C order when k_a > k_{a+1}), or -1. REQUIRES: a + 1 < depth.
  int32_t swapped_node(int a, int depth) const {
    if (k_[a] >= box_[a + 1]) return -1;
    int32_t node = tree_.child(a, path_[a], k_[a + 1]);
    node = tree_.child(a + 1, node, k_[a]);
    for (int d = a + 2; d < depth && node >= 0; ++d) node = tree_.child(d, node, k_[d]);
    return node;
  }

  // Codes the coefficients of line `line`; returns their largest |q|.
  uint32_t code_line(int32_t line, const Back& back) {
    const int last = rank_ - 1;
    std::span<int32_t> q = tree_.line(line);
    // The neighbouring lines' values (nullptr when that line is all zero).
    const int32_t* back_line[kMaxRank][2] = {};
    int64_t prefix_l1 = 0;
    for (int a = 0; a < last; ++a) {
      prefix_l1 += k_[a];
      for (int s = 0; s < 2; ++s) back_line[a][s] = back[a][s] >= 0 ? tree_.line(back[a][s]).data() : nullptr;
    }
    // The mirror: the coefficient with two adjacent digits swapped (the first a with
    // k_a > k_{a+1}), already coded; smooth fields of similar joints make it often equal.
    int mirror_axis = -1;
    const int32_t* mirror_line = nullptr;
    for (int a = 0; mirrors_ && a + 1 < last && mirror_axis < 0; ++a) {
      if (k_[a] > k_[a + 1]) {
        mirror_axis = a;
        const int32_t l = swapped_node(a, last);
        mirror_line = l >= 0 ? tree_.line(l).data() : nullptr;
      }
    }
    // The neighbouring lines that hold values, in the order their signs are looked at (axis
    // last - 1 down to 0); an all-zero line adds nothing to a sum and sets no sign.
    const int32_t* near_lines[kMaxRank];
    const int32_t* far_lines[kMaxRank];
    int near_count = 0, far_count = 0;
    for (int a = last - 1; a >= 0; --a) {
      if (k_[a] >= 1 && back_line[a][0] != nullptr) near_lines[near_count++] = back_line[a][0];
      if (k_[a] >= 2 && back_line[a][1] != nullptr) far_lines[far_count++] = back_line[a][1];
    }
    uint32_t largest = 0;
    for (int64_t k = 0; k < box_[last]; ++k) {
      // The mirror of this coefficient: from the line mirror above, or (axes last-1, last)
      // the coefficient k_{last-1} of the sibling line with digit k.
      int axis = mirror_axis;
      int32_t mirror = 0;
      if (axis >= 0) {
        mirror = mirror_line ? mirror_line[k] : 0;
      } else if (mirrors_ && last >= 1 && k_[last - 1] > k) {
        axis = last - 1;
        if (k_[last - 1] < box_[last]) {
          const int32_t l = tree_.child(last - 1, path_[last - 1], k);
          mirror = l >= 0 ? tree_.line(l)[static_cast<size_t>(k_[last - 1])] : 0;
        }
      }
      const int32_t v = q[static_cast<size_t>(k)];
      const uint32_t mirror_abs = static_cast<uint32_t>(std::abs(mirror));
      if (axis >= 0 && mirror != 0 &&
          side_.bit(models_->mirror_equal[std::min(axis, kMirrorAxes - 1)][bucket_of(mirror_abs)], v == mirror)) {
        q[static_cast<size_t>(k)] = mirror;
        largest = std::max(largest, mirror_abs);
        continue;
      }
      if (axis >= 0 && mirror != 0) {  // q != mirror: zero, the other sign, or another magnitude
        const int mb = bucket_of(mirror_abs);
        if (side_.bit(models_->mirror_zero[mb], v == 0)) continue;
        const bool flipped = side_.bit(models_->mirror_flipped[mb], (v < 0) != (mirror < 0)) != 0;
        const bool negative = flipped != (mirror < 0);
        uint32_t mag = 0;
        if (flipped) {
          mag = side_.uint(models_->magnitude_mirror[mb], static_cast<uint32_t>(std::abs(v)) - 1) + 1;
        } else {
          const uint32_t va = static_cast<uint32_t>(std::abs(v));
          const bool above = side_.bit(models_->mirror_above[mb], va > mirror_abs) != 0;
          if (above) {
            mag = mirror_abs + 1 + side_.uint(models_->mirror_delta[0][mb], va - mirror_abs - 1);
          } else {
            const uint32_t d = side_.uint(models_->mirror_delta[1][mb], mirror_abs - va - 1) + 1;
            mag = d >= mirror_abs ? 0 : mirror_abs - d;
          }
        }
        if (mag == 0 || mag > kMaxMagnitude) {  // only corrupt input gets here
          side_.fail();
          mag = 1;
        }
        q[static_cast<size_t>(k)] = negative ? -static_cast<int32_t>(mag) : static_cast<int32_t>(mag);
        largest = std::max(largest, mag);
        continue;
      }
      uint32_t near = 0, far = 0;
      int near_sign = 0, far_sign = 0;  // the first nonzero neighbour's sign: 0 none, 1 +, 2 -
      auto look = [&](int32_t x, uint32_t* sum, int* sign) {
        *sum += static_cast<uint32_t>(std::abs(x));
        if (*sign == 0 && x != 0) *sign = x > 0 ? 1 : 2;
      };
      if (k >= 1) {
        look(q[static_cast<size_t>(k - 1)], &near, &near_sign);
        if (k >= 2) look(q[static_cast<size_t>(k - 2)], &far, &far_sign);
      }
      for (int i = 0; i < near_count; ++i) look(near_lines[i][k], &near, &near_sign);
      for (int i = 0; i < far_count; ++i) look(far_lines[i][k], &far, &far_sign);
      const int64_t l1 = prefix_l1 + k;
      const int band = static_cast<int>(l1 < kBands - 2 ? l1 : kBands - 2 + (l1 & 1));
      const int bn = std::min(bucket_of(near), kPairBuckets - 1), bf = std::min(bucket_of(far), kPairBuckets - 1);
      AdaptiveBit& nonzero =
          axis < 0 ? models_->nonzero[band][bn][bf] : models_->nonzero_mirror0[band][std::min(bn, 1)][bf];
      if (!side_.bit(nonzero, v != 0)) continue;
      const bool negative = side_.bit(models_->negative[near_sign][far_sign], v < 0) != 0;
      const uint32_t mag = side_.uint(models_->magnitude[bucket_of(near + 2 * far)][band_group(band)],
                                      static_cast<uint32_t>(std::abs(v)) - 1) +
                           1;
      q[static_cast<size_t>(k)] = negative ? -static_cast<int32_t>(mag) : static_cast<int32_t>(mag);
      largest = std::max(largest, mag);
    }
    return largest;
  }

  CoefficientTree& tree_;
  int rank_;
  Coord box_;
  Side& side_;
  bool mirrors_;
  CoefficientModels* models_ = nullptr;
  Coord k_{};
  std::array<int32_t, kMaxRank> path_{};  // the nodes of the current prefix, by depth
};

}  // namespace

namespace {

void encode_with(const CoefficientTree& tree, bool mirrors, std::vector<uint8_t>* out) {
  auto models = std::make_unique<CoefficientModels>();
  BinaryRangeEncoder enc(out);
  enc.encode_raw(mirrors ? 1 : 0, 1);
  EncodeSide side(&enc);
  // The walk only reads the tree when encoding.
  TreeWalk<EncodeSide> walk(const_cast<CoefficientTree&>(tree), side, mirrors);
  walk.run(*models);
  enc.finish();
}

}  // namespace

void encode_coefficients(const CoefficientTree& tree, std::vector<uint8_t>* out) {
  // Mirrors cost a little where the field has no symmetry: keep the smaller stream.
  std::vector<uint8_t> with, without;
  encode_with(tree, true, &with);
  encode_with(tree, false, &without);
  const std::vector<uint8_t>& best = with.size() <= without.size() ? with : without;
  out->insert(out->end(), best.begin(), best.end());
}

size_t coefficient_models_bytes() { return sizeof(CoefficientModels); }

Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, CoefficientTree* tree,
                           std::span<uint8_t> models_memory) {
  // Fresh models by copy from one made once (they are trivially copyable), not built per block.
  static_assert(std::is_trivially_copyable_v<CoefficientModels>);
  static const CoefficientModels kFresh;
  auto* models = reinterpret_cast<CoefficientModels*>(models_memory.data());
  std::memcpy(static_cast<void*>(models), &kFresh, sizeof kFresh);
  tree->reset(rank, box);
  BinaryRangeDecoder dec(in);
  const bool mirrors = dec.decode_raw(1) != 0;
  DecodeSide side(&dec);
  TreeWalk<DecodeSide> walk(*tree, side, mirrors);
  walk.run(*models);
  if (side.failed()) return Status::corruption("field block coefficients: truncated or out of range");
  return Status::ok();
}

Status decode_coefficients(int rank, const Coord& box, std::span<const uint8_t> in, CoefficientTree* tree) {
  std::vector<uint64_t> models((sizeof(CoefficientModels) + 7) / 8);
  return decode_coefficients(rank, box, in, tree,
                             std::span<uint8_t>(reinterpret_cast<uint8_t*>(models.data()), models.size() * 8));
}

}  // namespace cspz::detail
