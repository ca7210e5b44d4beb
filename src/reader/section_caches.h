// The reader's two caches, one per section, with the decoders that fill them from the file.
//
// A load reads one block from the container (which checks its checksum), then decodes it into
// a cache slot: the field as float32, the mask as one byte per voxel (1 = forbidden).
// REQUIRES (of callers): a thread holds at most one pin over both caches at a time (see
// BlockCache), so that two threads never wait on each other's pins.
#pragma once

#include <atomic>
#include <memory>
#include <memory_resource>

#include "cspz/codec.h"
#include "cspz/container.h"
#include "reader/block_cache.h"

namespace cspz::detail {

class SectionCaches {
 public:
  // REQUIRES: container outlives the caches, and container.file().reads_in_place().
  static Result<std::unique_ptr<SectionCaches>> make(const ContainerReader& container, size_t budget_bytes,
                                                     std::pmr::memory_resource* memory);
  // What make() takes from its memory resource.
  static size_t memory_bytes(const ContainerReader& container, size_t budget_bytes);

  const BlockTiling& field_tiling() const { return container_.tiling(Section::kField); }
  const BlockTiling& mask_tiling() const { return container_.tiling(Section::kMask); }

  // Makes *pin hold the decoded block (float32 per voxel), loading it on a miss.
  Status pin_field(int64_t block, BlockCache::Pin* pin) const;
  // Makes *pin hold the decoded mask block (one byte per voxel), loading it on a miss.
  Status pin_mask(int64_t block, BlockCache::Pin* pin) const;

  BlockCacheStats field_stats() const { return field_cache_->stats(); }
  BlockCacheStats mask_stats() const { return mask_cache_->stats(); }
  uint64_t bytes_read() const { return bytes_read_.load(std::memory_order_relaxed); }
  size_t cache_bytes() const;

  SectionCaches(const ContainerReader& container, std::unique_ptr<FieldDecoder> field, std::unique_ptr<MaskDecoder> mask,
                size_t budget_bytes, std::pmr::memory_resource* memory);

 private:
  Status read(Section s, int64_t block, std::span<const uint8_t>* bytes) const;

  const ContainerReader& container_;
  std::unique_ptr<FieldDecoder> field_decoder_;
  std::unique_ptr<MaskDecoder> mask_decoder_;
  std::unique_ptr<BlockCache> field_cache_;
  std::unique_ptr<BlockCache> mask_cache_;
  mutable std::atomic<uint64_t> bytes_read_{0};
};

}  // namespace cspz::detail
