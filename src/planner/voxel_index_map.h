// A map from flat voxel index to a small integer, open addressing with linear probing: the grid
// search looks a voxel up for every neighbour it considers, and std::unordered_map's node per
// entry made that the search's cost.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace cspz::detail {

class VoxelIndexMap {
 public:
  VoxelIndexMap() { slots_.assign(size_t{1} << shift_bits_, Slot{}); }

  // The value stored for `key`, or `value_if_new` (stored now) when the key is new; second is
  // true when the key was inserted. REQUIRES: key >= 0.
  std::pair<int64_t, bool> find_or_insert(int64_t key, int64_t value_if_new) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    Slot& s = probe(key);
    if (s.key == key) return {s.value, false};
    s = Slot{key, value_if_new};
    ++size_;
    return {value_if_new, true};
  }
  int64_t size() const { return static_cast<int64_t>(size_); }

 private:
  struct Slot {
    int64_t key = -1;  // -1: empty
    int64_t value = 0;
  };

  // The slot holding `key`, or the empty slot where it would go.
  Slot& probe(int64_t key) {
    const size_t mask = slots_.size() - 1;
    // Fibonacci hashing: the top bits of key * 2^64 / phi spread nearby flat indices apart.
    size_t i = static_cast<size_t>((static_cast<uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> (64 - shift_bits_));
    while (slots_[i].key != -1 && slots_[i].key != key) i = (i + 1) & mask;
    return slots_[i];
  }

  void grow() {
    std::vector<Slot> old = std::move(slots_);
    ++shift_bits_;
    slots_.assign(old.size() * 2, Slot{});
    for (const Slot& s : old) {
      if (s.key != -1) probe(s.key) = s;
    }
  }

  int shift_bits_ = 10;
  std::vector<Slot> slots_;  // Invariant: 2^shift_bits_ slots, at most half full
  size_t size_ = 0;
};

}  // namespace cspz::detail
