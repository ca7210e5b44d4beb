// Working memory for the reader's block decodes: a few scratches, allocated when the reader
// opens, each holding the field decoder's and the mask decoder's scratch (codec.h,
// scratch_bytes). A block load borrows one for its decode and gives it back, so that decoding
// allocates nothing once the reader is open.
//
// Borrowing is one compare-and-swap on a scratch's busy flag, scanning from the first scratch
// (a single thread always reuses the first, so only its pages become resident); a thread that
// finds every scratch busy yields and scans again.
//
// A load decodes one section's block, so when preparing the mask decoder's scratch costs little
// against decoding a mask block (`mask_block_voxels` >= its scratch bytes: the mixing predictor's
// tables are smaller than a block), the two parts overlap, and a part is prepared
// (prepare_scratch) whenever its decoder takes the scratch after the other one. Otherwise they
// lie side by side and each is prepared once, at its first use.
//
// Invariant: a scratch's bytes are touched only by the thread whose Lease holds it.
// No deadlock: a holder only decodes, and waits on nothing, before giving the scratch back.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <span>

#include "cspz/codec.h"

namespace cspz::detail {

class DecodeScratchPool {
 public:
  // What a pool of `count` scratches for these decoders takes from its memory resource.
  static size_t memory_bytes(size_t count, const FieldDecoder& field, const MaskDecoder& mask,
                             int64_t mask_block_voxels);
  // The number of scratches `requested` asks for: itself, or one per hardware thread for 0.
  static size_t count_for(size_t requested);

  // REQUIRES: count >= 1; the decoders outlive the pool.
  DecodeScratchPool(size_t count, const FieldDecoder& field, const MaskDecoder& mask, int64_t mask_block_voxels,
                    std::pmr::memory_resource* memory);
  ~DecodeScratchPool();
  DecodeScratchPool(const DecodeScratchPool&) = delete;
  DecodeScratchPool& operator=(const DecodeScratchPool&) = delete;

  // A borrowed scratch; given back when destroyed.
  class Lease {
   public:
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease();
    // The part of one decoder, prepared for it. REQUIRES: one of the two per lease.
    std::span<uint8_t> field() const;
    std::span<uint8_t> mask() const;

   private:
    friend class DecodeScratchPool;
    Lease(const DecodeScratchPool* pool, size_t index) : pool_(pool), index_(index) {}
    const DecodeScratchPool* pool_;
    size_t index_;
  };

  // Waits until a scratch is free and lends it.
  Lease borrow() const;

  size_t count() const { return count_; }

 private:
  struct alignas(64) Entry {
    std::atomic<bool> busy{false};
    // Read and written by the holder only: whether each part is ready for its decoder.
    bool field_ready = false, mask_ready = false;
  };
  uint8_t* scratch(size_t index) const { return arena_ + index * stride_; }

  const FieldDecoder& field_;
  const MaskDecoder& mask_;
  size_t count_;
  size_t field_bytes_, mask_bytes_;
  bool overlap_;
  size_t mask_offset_, stride_;
  std::pmr::memory_resource* memory_;
  mutable std::pmr::vector<Entry> entries_;
  uint8_t* arena_;
};

}  // namespace cspz::detail
