// A fixed set of slots holding decoded blocks of one section, shared by the threads of a reader.
//
// The budget is fixed when the cache is made: slot_count slots of slot_bytes each, allocated
// once, together with a map from block number to slot; after that no call allocates. A thread
// pins a block (loading it into a slot on a miss), reads the slot's bytes, and unpins it.
// Eviction is CLOCK: a hit sets the slot's reference bit; the hand clears set bits and takes
// the first unpinned slot whose bit is clear.
//
// Concurrency: pin/unpin of a cached block is lock-free (one compare-and-swap on the slot's
// state word). A miss takes the cache's mutex only to claim a victim slot; the block is then
// loaded outside the mutex while the slot is marked busy, so loads of different blocks run in
// parallel and other threads wanting the same block wait for it rather than load it twice.
//
// A load may tag its slot (a byte kept beside it: the reader notes the form a field block is in),
// and each slot counts the voxels asked of it since its load (the reader's cost rule), and a pin
// that holds a block alone may load it again in place (reload), to change its form.
//
// Invariant: a slot's state word packs (block + 1, or 0 when empty) << 24 | busy << 23 | pins.
// A slot's bytes are written only while it is busy and unpinned (by the one thread that
// claimed it), and read only while pinned and not busy.
// REQUIRES (of callers): a thread holds at most one pin of a cache at a time. pin() releases
// the Pin it is given before it waits, so a thread never waits on itself.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <mutex>
#include <span>
#include <thread>
#include <type_traits>
#include <vector>

#include "cspz/limits.h"
#include "cspz/status.h"

namespace cspz::detail {

struct BlockCacheStats {
  uint64_t hits = 0;       // pins answered from a slot
  uint64_t loads = 0;      // blocks loaded (decoded) into a slot
  uint64_t evictions = 0;  // loaded blocks pushed out for another
};

class BlockCache {
 public:
  // Slot bytes are rounded up to this, and slots start at multiples of it.
  static constexpr size_t kSlotAlignment = 64;

  // The number of slots a byte budget buys: budget / slot size, but at least one, and no more
  // than there are blocks or kMaxCacheSlots (cspz/limits.h).
  static size_t slots_for_budget(size_t budget_bytes, size_t slot_bytes, int64_t block_count);
  // An upper bound on what a cache allocates from its memory resource (for callers that hand
  // it a fixed buffer).
  static size_t memory_bytes(int64_t block_count, size_t slot_bytes, size_t slot_count);

  // REQUIRES: block_count >= 1, slot_bytes >= 1, slot_count >= 1. With `prefault`, every page of
  // the slots is touched now, so that page faults stay out of the first queries.
  BlockCache(int64_t block_count, size_t slot_bytes, size_t slot_count,
             std::pmr::memory_resource* memory = std::pmr::get_default_resource(), bool prefault = true);
  ~BlockCache();
  BlockCache(const BlockCache&) = delete;
  BlockCache& operator=(const BlockCache&) = delete;

  // A pinned slot. While a Pin holds a block, its bytes stay put. Destroying or re-pinning
  // releases it.
  class Pin {
   public:
    Pin() = default;
    Pin(const Pin&) = delete;
    Pin& operator=(const Pin&) = delete;
    ~Pin() { release(); }
    void release();
    bool holds(const BlockCache* cache, int64_t block) const { return cache_ == cache && block_ == block; }
    // REQUIRES: holds a block.
    const uint8_t* data() const { return data_; }
    // The tag the block's load gave (0 for a load that sets none). REQUIRES: holds a block.
    uint8_t tag() const;
    // Adds n to the voxels asked of the block since it was loaded, and returns the new total.
    // REQUIRES: holds a block.
    uint64_t add_asked(uint64_t n) const;

   private:
    friend class BlockCache;
    BlockCache* cache_ = nullptr;
    uint32_t slot_ = 0;
    int64_t block_ = -1;
    const uint8_t* data_ = nullptr;
  };

  // Makes *pin hold `block`, calling load(std::span<uint8_t> slot) -> Status, or
  // load(std::span<uint8_t> slot, uint8_t* tag) -> Status for a load that tags the slot (with
  // the form it left the block in), to fill a slot on a miss. If load fails, the slot is given
  // back, *pin holds nothing, and its Status is returned (the next pin of that block loads again).
  // REQUIRES: 0 <= block < block_count().
  template <typename Load>
  Status pin(int64_t block, Load&& load, Pin* pin);

  // Loads the block *pin holds again, in place (to change its form), when no other pin holds it;
  // *reloaded says whether it did. The asked count starts again from 0. If load fails, the block
  // is dropped, *pin holds nothing, and its Status is returned.
  // REQUIRES: pin holds a block of this cache.
  template <typename Load>
  Status reload(Pin* pin, Load&& load, bool* reloaded);

  int64_t block_count() const { return block_count_; }
  size_t slot_bytes() const { return slot_bytes_; }
  size_t slot_count() const { return slot_count_; }
  BlockCacheStats stats() const;

 private:
  struct alignas(kSlotAlignment) Slot {
    std::atomic<uint64_t> state{0};
    std::atomic<uint64_t> asked{0};  // voxels asked since the load
    std::atomic<uint8_t> referenced{0};
    std::atomic<uint8_t> tag{0};  // written while busy, read while pinned
  };
  static constexpr uint64_t kBusy = uint64_t{1} << 23;
  static constexpr uint64_t kPinMask = kBusy - 1;
  static constexpr int kKeyShift = 24;
  // Every block number of a file within the limits fits the key, every slot number an int32.
  static_assert(kMaxSectionBlocks < (int64_t{1} << (64 - kKeyShift)));
  static_assert(kMaxCacheSlots <= static_cast<size_t>(INT32_MAX));
  static uint64_t key_of(int64_t block) { return static_cast<uint64_t>(block + 1) << kKeyShift; }
  static uint64_t key_bits(uint64_t state) { return state & ~((uint64_t{1} << kKeyShift) - 1); }

  // What a miss should do: load into `slot`, or wait for a block another thread is loading
  // (or for a slot to become unpinned).
  struct Claim {
    bool load;
    uint32_t slot;
  };

  template <typename Load>
  static Status run_load(Load& load, std::span<uint8_t> bytes, uint8_t* tag);
  bool try_pin(int64_t block, Pin* pin);
  bool try_make_busy(const Pin& pin);
  Claim claim(int64_t block);
  void publish(uint32_t slot, int64_t block, Pin* pin);
  void abandon(uint32_t slot, int64_t block);
  void unpin(uint32_t slot);
  uint8_t* slot_data(uint32_t slot) { return arena_ + static_cast<size_t>(slot) * slot_bytes_; }

  int64_t block_count_;
  size_t slot_bytes_;
  size_t slot_count_;
  std::pmr::vector<std::atomic<int32_t>> slot_of_block_;  // a hint; the slot's state decides
  std::pmr::vector<Slot> slots_;
  // The slots' bytes, slot_count x slot_bytes.
  std::pmr::memory_resource* memory_;
  uint8_t* arena_;
  std::mutex claim_mutex_;
  size_t clock_hand_ = 0;  // guarded by claim_mutex_
  std::atomic<uint64_t> hits_{0};
  std::atomic<uint64_t> loads_{0};
  std::atomic<uint64_t> evictions_{0};
};

template <typename Load>
Status BlockCache::pin(int64_t block, Load&& load, Pin* pin) {
  if (pin->holds(this, block)) {
    hits_.fetch_add(1, std::memory_order_relaxed);
    return Status::ok();
  }
  pin->release();
  for (;;) {
    if (try_pin(block, pin)) {
      hits_.fetch_add(1, std::memory_order_relaxed);
      return Status::ok();
    }
    const Claim c = claim(block);
    if (!c.load) {
      std::this_thread::yield();
      continue;
    }
    uint8_t tag = 0;
    Status loaded = run_load(load, std::span<uint8_t>(slot_data(c.slot), slot_bytes_), &tag);
    if (!loaded.is_ok()) {
      abandon(c.slot, block);
      return loaded;
    }
    slots_[c.slot].tag.store(tag, std::memory_order_relaxed);
    publish(c.slot, block, pin);
    loads_.fetch_add(1, std::memory_order_relaxed);
    return Status::ok();
  }
}

template <typename Load>
Status BlockCache::run_load(Load& load, std::span<uint8_t> bytes, uint8_t* tag) {
  if constexpr (std::is_invocable_v<Load&, std::span<uint8_t>, uint8_t*>) {
    return load(bytes, tag);
  } else {
    return load(bytes);
  }
}

template <typename Load>
Status BlockCache::reload(Pin* pin, Load&& load, bool* reloaded) {
  *reloaded = false;
  if (!try_make_busy(*pin)) return Status::ok();
  const uint32_t slot = pin->slot_;
  const int64_t block = pin->block_;
  // The slot is busy with no pin: forget *pin without unpinning.
  pin->cache_ = nullptr;
  pin->block_ = -1;
  uint8_t tag = 0;
  Status loaded = run_load(load, std::span<uint8_t>(slot_data(slot), slot_bytes_), &tag);
  if (!loaded.is_ok()) {
    abandon(slot, block);
    return loaded;
  }
  slots_[slot].tag.store(tag, std::memory_order_relaxed);
  publish(slot, block, pin);
  loads_.fetch_add(1, std::memory_order_relaxed);
  *reloaded = true;
  return Status::ok();
}

}  // namespace cspz::detail
