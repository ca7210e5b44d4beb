#include "reader/block_cache.h"

#include <algorithm>
#include <cstring>

namespace cspz::detail {

namespace {
size_t round_up(size_t n, size_t to) { return (n + to - 1) / to * to; }
}  // namespace

size_t BlockCache::slots_for_budget(size_t budget_bytes, size_t slot_bytes, int64_t block_count) {
  const size_t slot = round_up(slot_bytes, kSlotAlignment);
  const size_t n = std::min({budget_bytes / slot, static_cast<size_t>(block_count), kMaxCacheSlots});
  return n == 0 ? 1 : n;
}

size_t BlockCache::memory_bytes(int64_t block_count, size_t slot_bytes, size_t slot_count) {
  // Each of the three arrays may need up to one alignment's worth of padding.
  return static_cast<size_t>(block_count) * sizeof(std::atomic<int32_t>) + slot_count * sizeof(Slot) +
         slot_count * round_up(slot_bytes, kSlotAlignment) + 3 * kSlotAlignment;
}

BlockCache::BlockCache(int64_t block_count, size_t slot_bytes, size_t slot_count, std::pmr::memory_resource* memory,
                       bool prefault)
    : block_count_(block_count),
      slot_bytes_(round_up(slot_bytes, kSlotAlignment)),
      slot_count_(slot_count),
      slot_of_block_(static_cast<size_t>(block_count), memory),
      slots_(slot_count, memory),
      memory_(memory),
      arena_(static_cast<uint8_t*>(memory->allocate(slot_count * slot_bytes_, kSlotAlignment))) {
  for (auto& s : slot_of_block_) s.store(-1, std::memory_order_relaxed);
  // Touching every page now keeps page faults out of the first queries: a fault costs several
  // microseconds (more in a virtual machine), a block's slot spans several pages, and a
  // controller wants its first query as fast as its later ones.
  if (prefault) std::memset(arena_, 0, slot_count_ * slot_bytes_);
}

BlockCache::~BlockCache() { memory_->deallocate(arena_, slot_count_ * slot_bytes_, kSlotAlignment); }

bool BlockCache::try_pin(int64_t block, Pin* pin) {
  const int32_t s = slot_of_block_[static_cast<size_t>(block)].load(std::memory_order_relaxed);
  if (s < 0) return false;
  Slot& slot = slots_[static_cast<size_t>(s)];
  const uint64_t key = key_of(block);
  uint64_t state = slot.state.load(std::memory_order_relaxed);
  do {
    if (key_bits(state) != key || (state & kBusy) != 0) return false;
  } while (!slot.state.compare_exchange_weak(state, state + 1, std::memory_order_acquire, std::memory_order_relaxed));
  if (slot.referenced.load(std::memory_order_relaxed) == 0) slot.referenced.store(1, std::memory_order_relaxed);
  pin->cache_ = this;
  pin->slot_ = static_cast<uint32_t>(s);
  pin->block_ = block;
  pin->data_ = slot_data(static_cast<uint32_t>(s));
  return true;
}

BlockCache::Claim BlockCache::claim(int64_t block) {
  std::lock_guard<std::mutex> lock(claim_mutex_);
  const int32_t present = slot_of_block_[static_cast<size_t>(block)].load(std::memory_order_relaxed);
  if (present >= 0 &&
      key_bits(slots_[static_cast<size_t>(present)].state.load(std::memory_order_acquire)) == key_of(block)) {
    return {false, 0};  // cached or being loaded by another thread
  }
  // Two turns of the hand: the first may only clear reference bits.
  for (size_t scanned = 0; scanned < 2 * slot_count_; ++scanned) {
    const size_t s = clock_hand_;
    clock_hand_ = clock_hand_ + 1 == slot_count_ ? 0 : clock_hand_ + 1;
    Slot& slot = slots_[s];
    uint64_t state = slot.state.load(std::memory_order_relaxed);
    if ((state & (kBusy | kPinMask)) != 0) continue;
    if (slot.referenced.load(std::memory_order_relaxed) != 0) {
      slot.referenced.store(0, std::memory_order_relaxed);
      continue;
    }
    // Acquire: the last reader's unpin (a release) happens before we overwrite the bytes.
    if (!slot.state.compare_exchange_strong(state, key_of(block) | kBusy, std::memory_order_acquire,
                                            std::memory_order_relaxed)) {
      continue;  // pinned meanwhile
    }
    if (key_bits(state) != 0) {
      const int64_t old_block = static_cast<int64_t>(key_bits(state) >> kKeyShift) - 1;
      slot_of_block_[static_cast<size_t>(old_block)].store(-1, std::memory_order_relaxed);
      evictions_.fetch_add(1, std::memory_order_relaxed);
    }
    slot_of_block_[static_cast<size_t>(block)].store(static_cast<int32_t>(s), std::memory_order_relaxed);
    return {true, static_cast<uint32_t>(s)};
  }
  return {false, 0};  // every slot is pinned
}

bool BlockCache::try_make_busy(const Pin& pin) {
  Slot& slot = slots_[pin.slot_];
  uint64_t alone = key_of(pin.block_) | 1;
  // Acquire: other threads' unpins (releases) happen before we overwrite the bytes.
  return slot.state.compare_exchange_strong(alone, key_of(pin.block_) | kBusy, std::memory_order_acquire,
                                            std::memory_order_relaxed);
}

void BlockCache::publish(uint32_t slot, int64_t block, Pin* pin) {
  Slot& s = slots_[slot];
  s.referenced.store(1, std::memory_order_relaxed);
  s.asked.store(0, std::memory_order_relaxed);
  // Release: the loaded bytes happen before any pin that sees the slot not busy.
  s.state.store(key_of(block) | 1, std::memory_order_release);
  pin->cache_ = this;
  pin->slot_ = slot;
  pin->block_ = block;
  pin->data_ = slot_data(slot);
}

void BlockCache::abandon(uint32_t slot, int64_t block) {
  std::lock_guard<std::mutex> lock(claim_mutex_);
  auto& entry = slot_of_block_[static_cast<size_t>(block)];
  if (entry.load(std::memory_order_relaxed) == static_cast<int32_t>(slot)) entry.store(-1, std::memory_order_relaxed);
  slots_[slot].referenced.store(0, std::memory_order_relaxed);
  slots_[slot].state.store(0, std::memory_order_release);
}

void BlockCache::unpin(uint32_t slot) {
  // Release: this thread's reads of the bytes happen before a later overwrite.
  slots_[slot].state.fetch_sub(1, std::memory_order_release);
}

uint8_t BlockCache::Pin::tag() const { return cache_->slots_[slot_].tag.load(std::memory_order_relaxed); }

uint64_t BlockCache::Pin::add_asked(uint64_t n) const {
  return cache_->slots_[slot_].asked.fetch_add(n, std::memory_order_relaxed) + n;
}

void BlockCache::Pin::release() {
  if (cache_ == nullptr) return;
  cache_->unpin(slot_);
  cache_ = nullptr;
  block_ = -1;
  data_ = nullptr;
}

BlockCacheStats BlockCache::stats() const {
  return {hits_.load(std::memory_order_relaxed), loads_.load(std::memory_order_relaxed),
          evictions_.load(std::memory_order_relaxed)};
}

}  // namespace cspz::detail
