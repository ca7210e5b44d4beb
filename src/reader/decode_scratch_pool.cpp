#include "reader/decode_scratch_pool.h"

#include <algorithm>
#include <thread>

namespace cspz::detail {

namespace {

constexpr size_t kAlignment = 64;
constexpr size_t kMaxScratches = 64;

size_t round_up(size_t n) { return (n + kAlignment - 1) / kAlignment * kAlignment; }

bool parts_overlap(const MaskDecoder& mask, int64_t mask_block_voxels) {
  return static_cast<uint64_t>(mask_block_voxels) >= mask.scratch_bytes();
}

size_t stride_of(const FieldDecoder& field, const MaskDecoder& mask, bool overlap) {
  const size_t f = round_up(field.scratch_bytes()), m = round_up(mask.scratch_bytes());
  return std::max<size_t>(kAlignment, overlap ? std::max(f, m) : f + m);
}

}  // namespace

size_t DecodeScratchPool::memory_bytes(size_t count, const FieldDecoder& field, const MaskDecoder& mask,
                                       int64_t mask_block_voxels) {
  return count * stride_of(field, mask, parts_overlap(mask, mask_block_voxels)) + count * sizeof(Entry) +
         2 * kAlignment;
}

size_t DecodeScratchPool::count_for(size_t requested) {
  if (requested > 0) return std::min(requested, kMaxScratches);
  return std::clamp<size_t>(std::thread::hardware_concurrency(), 1, kMaxScratches);
}

DecodeScratchPool::DecodeScratchPool(size_t count, const FieldDecoder& field, const MaskDecoder& mask,
                                     int64_t mask_block_voxels, std::pmr::memory_resource* memory)
    : field_(field),
      mask_(mask),
      count_(count),
      field_bytes_(round_up(field.scratch_bytes())),
      mask_bytes_(round_up(mask.scratch_bytes())),
      overlap_(parts_overlap(mask, mask_block_voxels)),
      mask_offset_(overlap_ ? 0 : field_bytes_),
      stride_(stride_of(field, mask, overlap_)),
      memory_(memory),
      entries_(count, memory),
      // Not touched here: a scratch's pages become resident only as far as its decodes reach.
      arena_(static_cast<uint8_t*>(memory->allocate(count * stride_, kAlignment))) {}

DecodeScratchPool::~DecodeScratchPool() { memory_->deallocate(arena_, count_ * stride_, kAlignment); }

DecodeScratchPool::Lease DecodeScratchPool::borrow() const {
  for (;;) {
    for (size_t i = 0; i < count_; ++i) {
      Entry& e = entries_[i];
      bool expected = false;
      // Acquire: the previous holder's writes to the scratch happen before ours.
      if (e.busy.load(std::memory_order_relaxed) ||
          !e.busy.compare_exchange_strong(expected, true, std::memory_order_acquire, std::memory_order_relaxed)) {
        continue;
      }
      return Lease(this, i);
    }
    std::this_thread::yield();
  }
}

DecodeScratchPool::Lease::~Lease() {
  // Release: our writes to the scratch happen before the next holder's.
  pool_->entries_[index_].busy.store(false, std::memory_order_release);
}

std::span<uint8_t> DecodeScratchPool::Lease::field() const {
  Entry& e = pool_->entries_[index_];
  const std::span<uint8_t> part(pool_->scratch(index_), pool_->field_bytes_);
  if (!e.field_ready) pool_->field_.prepare_scratch(part);
  e.field_ready = true;
  if (pool_->overlap_) e.mask_ready = false;  // the field's decode writes over the mask's part
  return part;
}

std::span<uint8_t> DecodeScratchPool::Lease::mask() const {
  Entry& e = pool_->entries_[index_];
  const std::span<uint8_t> part(pool_->scratch(index_) + pool_->mask_offset_, pool_->mask_bytes_);
  if (!e.mask_ready) pool_->mask_.prepare_scratch(part);
  e.mask_ready = true;
  if (pool_->overlap_) e.field_ready = false;
  return part;
}

}  // namespace cspz::detail
