// The nonzero quantised coefficients of a block's box, as the prefix tree the entropy coder
// walks and the inverse transform evaluates: memory grows with the nonzero coefficients, never
// with the box (a whole-axis 19^6 block has 47 million box positions and some 30,000 nonzeros).
//
// A node at depth d (0 <= d < rank) stands for a prefix (k_0..k_{d-1}) under which some
// coefficient is nonzero; the root (depth 0) always exists. Nodes at depth rank - 1 are the
// "lines": each holds the box[rank - 1] coefficients (zeros included) of its prefix. A node of
// a smaller depth d holds box[d] child slots (digit k_d), empty (-1) where the child prefix
// has no nonzero coefficient. Within a depth, nodes are numbered in C order of their prefixes
// (the order of a depth-first walk), so a node's children are consecutive. For rank 1 the root
// is the only line. Every node also keeps the largest |q| below it.
#pragma once

#include <cstdint>
#include <memory_resource>
#include <span>
#include <vector>

#include "cspz/grid.h"

namespace cspz::detail {

class CoefficientTree {
 public:
  // A tree whose arrays take their memory from `memory`. With `reserve_full_box` (for a
  // decoder's scratch arena), each reset first gives every array room for all the nodes and
  // lines its box can hold, allocated once at its largest, so that growing the tree allocates
  // nothing more.
  explicit CoefficientTree(std::pmr::memory_resource* memory = std::pmr::get_default_resource(),
                           bool reserve_full_box = false);

  // An empty tree (the root only) over the box. REQUIRES: 1 <= rank <= kMaxRank, box[a] >= 1.
  void reset(int rank, const Coord& box);
  // What a reset of a tree made with reserve_full_box allocates for a box of `shape` (a bound
  // for any box inside it), with room for each array's alignment.
  static size_t full_box_bytes(int rank, const Coord& shape);
  // The tree of the nonzero coefficients of q, whose C-order array has shape `shape`
  // (shape[a] >= box[a]); only the box [0, box) of it is read. REQUIRES as reset.
  void assign_dense(int rank, const Coord& box, const Coord& shape, std::span<const int32_t> q);

  int rank() const { return rank_; }
  const Coord& box() const { return box_; }
  int line_depth() const { return rank_ - 1; }

  int32_t node_count(int depth) const { return static_cast<int32_t>(max_abs_[depth].size()); }
  int32_t line_count() const { return node_count(line_depth()); }
  // The child of `node` (depth d < rank - 1) with digit k, or -1.
  int32_t child(int depth, int32_t node, int64_t k) const {
    return node < 0 ? -1 : children_[depth][static_cast<size_t>(node * box_[depth] + k)];
  }
  // Appends the child with digit k to `node` and returns its id. REQUIRES: children are added
  // in C order of their prefixes (depth first), the slot is empty, depth < rank - 1.
  int32_t add_child(int depth, int32_t node, int64_t k);

  uint32_t max_abs(int depth, int32_t node) const { return node < 0 ? 0u : max_abs_[depth][static_cast<size_t>(node)]; }
  void set_max_abs(int depth, int32_t node, uint32_t m) { max_abs_[depth][static_cast<size_t>(node)] = m; }

  // The box[rank - 1] coefficients of line l.
  std::span<int32_t> line(int32_t l) {
    return {values_.data() + static_cast<size_t>(l * box_[rank_ - 1]), static_cast<size_t>(box_[rank_ - 1])};
  }
  std::span<const int32_t> line(int32_t l) const {
    return {values_.data() + static_cast<size_t>(l * box_[rank_ - 1]), static_cast<size_t>(box_[rank_ - 1])};
  }
  // Every line's values, line after line.
  std::span<const int32_t> values() const { return values_; }

  // fn(prefix, l) for every line l, in C order; prefix holds k_0..k_{rank-2} (the rest 0).
  template <typename Fn>
  void for_each_line(Fn&& fn) const {
    Coord k{};
    visit_lines(0, 0, k, fn);
  }

  // fn(k, q) for every nonzero coefficient, in C order of k.
  template <typename Fn>
  void for_each_nonzero(Fn&& fn) const {
    for_each_line([&](const Coord& prefix, int32_t l) {
      Coord k = prefix;
      const int last = rank_ - 1;
      const std::span<const int32_t> v = line(l);
      for (k[last] = 0; k[last] < box_[last]; ++k[last]) {
        if (v[static_cast<size_t>(k[last])] != 0) fn(static_cast<const Coord&>(k), v[static_cast<size_t>(k[last])]);
      }
    });
  }

 private:
  template <typename Fn>
  void visit_lines(int depth, int32_t node, Coord& k, Fn& fn) const {
    if (depth >= rank_ - 1 || depth >= kMaxRank - 1) {
      fn(static_cast<const Coord&>(k), node);
      return;
    }
    for (k[depth] = 0; k[depth] < box_[depth]; ++k[depth]) {
      const int32_t c = child(depth, node, k[depth]);
      if (c >= 0) visit_lines(depth + 1, c, k, fn);
    }
    k[depth] = 0;
  }
  int rank_ = 0;
  Coord box_{};
  bool reserve_full_box_;
  std::pmr::vector<int32_t> children_[kMaxRank];  // depth d < rank - 1: box[d] slots per node
  std::pmr::vector<uint32_t> max_abs_[kMaxRank];  // per depth, per node
  std::pmr::vector<int32_t> values_;              // box[rank - 1] per line
};

}  // namespace cspz::detail
