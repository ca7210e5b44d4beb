#include "codec/coefficient_tree.h"

#include <algorithm>
#include <cstdlib>

namespace cspz::detail {

namespace {

// The most nodes of depth d (prefixes k_0..k_{d-1}) a box of `shape` holds.
size_t nodes_at_most(const Coord& shape, int depth) {
  size_t n = 1;
  for (int a = 0; a < depth; ++a) n *= static_cast<size_t>(shape[a]);
  return n;
}

constexpr size_t kArrayPadding = 64;  // per array, for the arena's alignment

}  // namespace

CoefficientTree::CoefficientTree(std::pmr::memory_resource* memory, bool reserve_full_box)
    : reserve_full_box_(reserve_full_box),
      children_{std::pmr::vector<int32_t>(memory), std::pmr::vector<int32_t>(memory), std::pmr::vector<int32_t>(memory),
                std::pmr::vector<int32_t>(memory), std::pmr::vector<int32_t>(memory), std::pmr::vector<int32_t>(memory),
                std::pmr::vector<int32_t>(memory), std::pmr::vector<int32_t>(memory)},
      max_abs_{std::pmr::vector<uint32_t>(memory), std::pmr::vector<uint32_t>(memory),
               std::pmr::vector<uint32_t>(memory), std::pmr::vector<uint32_t>(memory),
               std::pmr::vector<uint32_t>(memory), std::pmr::vector<uint32_t>(memory),
               std::pmr::vector<uint32_t>(memory), std::pmr::vector<uint32_t>(memory)},
      values_(memory) {
  static_assert(kMaxRank == 8, "one initialiser per depth");
}

size_t CoefficientTree::full_box_bytes(int rank, const Coord& shape) {
  size_t bytes = nodes_at_most(shape, rank) * sizeof(int32_t) + kArrayPadding;
  for (int d = 0; d < rank; ++d) {
    bytes += nodes_at_most(shape, d) * sizeof(uint32_t) + kArrayPadding;
    if (d < rank - 1) bytes += nodes_at_most(shape, d + 1) * sizeof(int32_t) + kArrayPadding;
  }
  return bytes;
}

void CoefficientTree::reset(int rank, const Coord& box) {
  rank_ = rank;
  box_ = box;
  for (int d = 0; d < kMaxRank; ++d) {
    children_[d].clear();
    max_abs_[d].clear();
  }
  values_.clear();
  if (reserve_full_box_) {
    for (int d = 0; d < rank; ++d) {
      max_abs_[d].reserve(nodes_at_most(box, d));
      if (d < rank - 1) children_[d].reserve(nodes_at_most(box, d + 1));
    }
    values_.reserve(nodes_at_most(box, rank));
  }
  max_abs_[0].push_back(0);
  if (rank == 1) {
    values_.assign(static_cast<size_t>(box[0]), 0);
  } else {
    children_[0].assign(static_cast<size_t>(box[0]), -1);
  }
}

int32_t CoefficientTree::add_child(int depth, int32_t node, int64_t k) {
  const int next = depth + 1;
  const int32_t id = node_count(next);
  max_abs_[next].push_back(0);
  if (next < rank_ - 1) {
    children_[next].resize(children_[next].size() + static_cast<size_t>(box_[next]), -1);
  } else {
    values_.resize(values_.size() + static_cast<size_t>(box_[next]), 0);
  }
  children_[depth][static_cast<size_t>(node * box_[depth] + k)] = id;
  return id;
}

void CoefficientTree::assign_dense(int rank, const Coord& box, const Coord& shape, std::span<const int32_t> q) {
  reset(rank, box);
  const int last = rank - 1;
  int64_t lines = 1;
  for (int a = 0; a < last; ++a) lines *= box[a];
  Coord p{};  // the line's prefix
  for (int64_t i = 0; i < lines; ++i) {
    int64_t offset = 0;
    for (int a = 0; a < last; ++a) offset = offset * shape[a] + p[a];
    const int32_t* src = q.data() + offset * shape[last];
    uint32_t m = 0;
    for (int64_t k = 0; k < box[last]; ++k) m = std::max(m, static_cast<uint32_t>(std::abs(src[k])));
    if (m != 0) {
      int32_t node = 0;
      max_abs_[0][0] = std::max(max_abs_[0][0], m);
      for (int d = 0; d < last; ++d) {
        int32_t c = child(d, node, p[d]);
        if (c < 0) c = add_child(d, node, p[d]);
        node = c;
        max_abs_[d + 1][static_cast<size_t>(node)] = std::max(max_abs_[d + 1][static_cast<size_t>(node)], m);
      }
      std::copy(src, src + box[last], line(node).begin());
    }
    next_coord(last, Coord{}, box, p);
  }
}

}  // namespace cspz::detail
