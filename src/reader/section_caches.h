// The reader's two caches, one per section, with the decoders that fill them from the file.
//
// A load reads one block from the container (which checks its checksum), then puts it in a
// cache slot: the mask as one byte per voxel (1 = forbidden); the field as float32 per voxel, or,
// when its codec has a sparse form (SparseFieldForm: the DCT's nonzero coefficients), as that
// form, by the cost rule below.
//
// Cost rule (field blocks). Decoding a block costs about its voxel count V (each voxel's share of
// the separable inverse transform); evaluating one voxel from the sparse form costs its term count
// T. A block is loaded in sparse form when T x asked < V, where `asked` is the voxels the query
// that loads it will read (1 for a value, the cell's corners for linear interpolation, the part
// of a box for a region); it stays sparse while T x (the voxels asked of it since its load) < V,
// and is decoded in place once that total reaches V (when no other thread holds it). This is the
// rent-or-buy rule: a block asked few voxels never pays for a decode, and one asked many pays at
// most about twice what decoding it at once would have cost. A block whose decoded size exceeds
// a nonzero cache budget (a whole-axis DCT file, where one block is the whole space) is kept
// sparse whatever it is asked: its slots are then sized by the budget, not by the block. A field
// of one block whose codec tells the size of its sparse form from the block's bytes (a tensor
// train) is loaded in that form when the caches are made, into one slot: of that size when the
// budget does not hold the decoded block (it then stays sparse), else of the decoded block's
// (the cost rule above may decode it in place).
//
// Decodes run in a scratch borrowed from the caches' pool (decode_scratch_pool.h) for the
// length of the load, so that no load allocates.
//
// Mask blocks that are all free or all forbidden (the mask codec says so from their first byte)
// are answered from a per-block class, read and checked once, without a decode or a cache slot.
// A mask codec that answers a voxel alone (the analytic scheme) is asked one voxel at a time,
// and decodes a block only for a region. A tiled mask whose records (MaskTileAccess) fit the
// budget is held whole (resident_tiles.h; the rule: layout_of in section_caches.cpp): a query into
// a mixed cell then reads its tile's record, once a query has decoded that tile.
//
// REQUIRES (of callers): a thread holds at most one pin over both caches at a time (see
// BlockCache), so that two threads never wait on each other's pins.
#pragma once

#include <atomic>
#include <memory>
#include <memory_resource>

#include "cspz/codec.h"
#include "cspz/container.h"
#include "cspz/mask.h"
#include "cspz/reader.h"
#include "reader/block_cache.h"
#include "reader/block_locator.h"
#include "reader/decode_scratch_pool.h"
#include "reader/resident_tiles.h"

namespace cspz::detail {

// A pinned field block, decoded or in sparse form.
class FieldPin {
 public:
  // The value at `voxel`, which lies in the pinned block at `spot`.
  float value(const BlockSpot& spot, const Coord& voxel) const {
    if (sparse_ == nullptr) return reinterpret_cast<const float*>(pin_.data())[spot.offset];
    return sparse_value(voxel);
  }
  // The voxels of `part` (inside the pinned block, whose box is block_box) into a box's array.
  void copy_part(int rank, const IndexBox& part, const IndexBox& block_box, const IndexBox& box, float* out) const;
  void release() { pin_.release(); }

 private:
  friend class SectionCaches;
  float sparse_value(const Coord& voxel) const;

  BlockCache::Pin pin_;
  const SparseFieldForm* sparse_ = nullptr;  // set while the pinned block is in sparse form
  const Coord* edge_ = nullptr;
  int rank_ = 0;
};

class SectionCaches {
 public:
  // REQUIRES: container outlives the caches, and container.file().reads_in_place().
  // Without `sparse`, every field block is decoded. `scratches`: decode scratches to keep
  // (DecodeScratchPool::count_for).
  static Result<std::unique_ptr<SectionCaches>> make(const ContainerReader& container, size_t budget_bytes, bool sparse,
                                                     size_t scratches, std::pmr::memory_resource* memory);
  // What make() takes from its memory resource (all zero when make() would fail).
  static ReaderMemory memory(const ContainerReader& container, size_t budget_bytes, bool sparse, size_t scratches);

  const BlockTiling& field_tiling() const { return container_.tiling(Section::kField); }
  // The mask cache's units: the mask codec's tiles when it has them (MaskTileAccess), else the
  // section's blocks. pin_mask and mask_uniform take a unit's index.
  const BlockTiling& mask_tiling() const { return mask_units_; }

  // Makes *pin hold field block `block`, loading it on a miss, for a query that will read
  // `asked` of its voxels (the cost rule above).
  Status pin_field(int64_t block, uint64_t asked, FieldPin* pin) const;
  // The voxels of `part` of field block `block` (whose box is block_box) into a box's array,
  // through pin_field. A block kept sparse because a decoded block does not fit a slot is
  // decoded once into temporary memory instead when the part asks more of it than its sparse
  // form costs (terms x part voxels >= block voxels): a large read must not pay a coefficient
  // sum per voxel.
  Status copy_field_part(int64_t block, const IndexBox& part, const IndexBox& block_box, const IndexBox& box,
                         float* out, FieldPin* pin) const;
  // Makes *pin hold the decoded mask block (one byte per voxel), loading it on a miss.
  Status pin_mask(int64_t block, BlockCache::Pin* pin) const;
  // Whether `voxel` is forbidden: from the mask codec's per-voxel answer when it has one
  // (MaskDecoder::voxel_oracle), else from its mask unit's class when that is uniform (no decode,
  // no slot), else from the decoded unit, which *pin then holds.
  Status forbidden_voxel(const Coord& voxel, BlockCache::Pin* pin, bool* forbidden) const;
  // Whether mask block `block` is all free (0) or all forbidden (1), in *uniform; -1 when it
  // is mixed (or its codec cannot tell without decoding). Reads and checks the block once.
  Status mask_uniform(int64_t block, int* uniform) const;

  BlockCacheStats field_stats() const { return field_cache_->stats(); }
  BlockCacheStats mask_stats() const { return mask_cache_->stats(); }
  // Mask tiles held whole so far (0 when the mask is not held whole).
  int64_t mask_tiles_held() const { return mask_records_ != nullptr ? mask_records_->held() : 0; }
  uint64_t bytes_read() const { return bytes_read_.load(std::memory_order_relaxed); }
  // Field loads that left the block in sparse form (field_stats().loads counts them too).
  uint64_t sparse_loads() const { return sparse_loads_.load(std::memory_order_relaxed); }
  size_t cache_bytes() const;

  // `resident_bytes`: the slot of a one-block field held in sparse form from the start, or 0.
  SectionCaches(const ContainerReader& container, std::unique_ptr<FieldDecoder> field,
                std::unique_ptr<MaskDecoder> mask, size_t budget_bytes, bool sparse, size_t resident_bytes,
                size_t scratches, std::pmr::memory_resource* memory);

 private:
  Status read(Section s, int64_t block, std::span<const uint8_t>* bytes) const;

  const ContainerReader& container_;
  std::unique_ptr<FieldDecoder> field_decoder_;
  std::unique_ptr<MaskDecoder> mask_decoder_;
  const SparseFieldForm* sparse_;               // the field codec's, or nullptr
  const MaskBlockClassifier* mask_classifier_;  // the mask codec, when it tells uniform blocks
  MaskTileAccess* mask_tiles_;                  // the mask codec, when it decodes tiles (bound in make())
  const ForbiddenOracle* mask_oracle_;          // the mask codec, when it answers voxels alone
  const BlockTiling& mask_units_;
  bool sparse_only_ = false;  // field slots smaller than a decoded block: every block stays sparse
  std::unique_ptr<BlockCache> field_cache_;
  std::unique_ptr<BlockCache> mask_cache_;
  std::unique_ptr<ResidentTiles> mask_records_;  // when the mask is held whole
  std::unique_ptr<DecodeScratchPool> scratch_pool_;
  // Per mask block (none with tiles): 0 not yet read, else 1 + MaskBlockClass.
  mutable std::pmr::vector<std::atomic<uint8_t>> mask_class_;
  mutable std::atomic<uint64_t> bytes_read_{0};
  mutable std::atomic<uint64_t> sparse_loads_{0};
};

}  // namespace cspz::detail
