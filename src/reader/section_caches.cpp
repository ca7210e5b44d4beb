#include "reader/section_caches.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "cspz/limits.h"

namespace cspz::detail {

namespace {

size_t decoded_field_bytes(const ContainerReader& c) {
  return static_cast<size_t>(c.tiling(Section::kField).max_block_voxels()) * sizeof(float);
}
// What the mask cache holds: the codec's tiles when it has them, else the section's blocks.
const BlockTiling& mask_units(const ContainerReader& c, MaskDecoder& mask) {
  MaskTileAccess* tiles = mask.tile_access();
  return tiles != nullptr ? tiles->tiles() : c.tiling(Section::kMask);
}

// A sparse-only field cache keeps up to this many slots, each at least kMinSparseSlotBytes.
constexpr size_t kSparseSlots = 4;
constexpr size_t kMinSparseSlotBytes = size_t{64} << 10;

// How the budget becomes slots.
struct CacheLayout {
  size_t field_slot_bytes, field_slots, mask_slot_bytes, mask_slots;
  bool sparse_only;     // field slots sized by the budget, smaller than a decoded block
  bool resident;        // the one field block is loaded in sparse form when the caches are made
  size_t mask_records;  // ResidentTiles' memory when the mask is held whole, else 0
};

// The slot bytes of a one-block field's sparse form, when its codec tells them from the block's
// bytes (SparseFieldForm::sparse_bytes); 0 otherwise, and when the block is damaged: its queries
// then fail as any damaged block's do, and the rest of the file still serves.
size_t resident_sparse_bytes(const ContainerReader& c, const SparseFieldForm* sparse) {
  if (sparse == nullptr || c.tiling(Section::kField).block_count() != 1 || !c.stores_blocks(Section::kField)) {
    return 0;
  }
  std::span<const uint8_t> bytes;
  if (!c.read_block(Section::kField, 0, nullptr, &bytes).is_ok()) return 0;
  const Result<size_t> n = sparse->sparse_bytes(0, bytes);
  if (!n.is_ok()) return 0;
  return (*n + BlockCache::kSlotAlignment - 1) / BlockCache::kSlotAlignment * BlockCache::kSlotAlignment;
}

// The budget splits in proportion to the two sections' decoded block sizes, so both keep about
// the same number of blocks (a query needs the field and the mask of the same place). A field of
// one block whose sparse form takes `resident` bytes, no more than the block decoded nor than a
// nonzero budget, keeps one slot: of the decoded block's size when the budget holds it and a mask
// block beside it (the cost rule may then decode it in place), else of the sparse form's size
// (held sparse); the mask gets the rest. When a decoded field block exceeds a (nonzero) budget and
// the codec has a sparse form, the field gets half the budget in up to kSparseSlots slots and
// holds every block in sparse form. A budget of 0 keeps one decoded block of each section (or
// the resident sparse form), which serves every file.
CacheLayout slot_layout(const ContainerReader& c, const BlockTiling& mask_units, bool has_sparse, size_t resident,
                        size_t budget) {
  const size_t f = decoded_field_bytes(c), m = static_cast<size_t>(mask_units.max_block_voxels());
  const int64_t field_blocks = c.tiling(Section::kField).block_count();
  const int64_t mask_blocks = mask_units.block_count();
  CacheLayout l{};
  l.field_slot_bytes = f;
  l.mask_slot_bytes = m;
  if (has_sparse && resident > 0 && resident <= f && (budget == 0 || resident <= budget)) {
    l.resident = true;
    const bool decoded_fits = budget > 0 && f + m <= budget;
    l.sparse_only = !decoded_fits;
    l.field_slot_bytes = decoded_fits ? f : resident;
    l.field_slots = 1;
    l.mask_slots =
        BlockCache::slots_for_budget(budget > l.field_slot_bytes ? budget - l.field_slot_bytes : 0, m, mask_blocks);
    return l;
  }
  l.sparse_only = has_sparse && budget > 0 && f > budget;
  if (l.sparse_only) {
    const size_t share = budget / 2;
    l.field_slots = std::clamp<size_t>(share / kMinSparseSlotBytes, 1,
                                       std::min<size_t>(kSparseSlots, static_cast<size_t>(field_blocks)));
    l.field_slot_bytes = std::max(kMinSparseSlotBytes, share / l.field_slots);
    l.mask_slots = BlockCache::slots_for_budget(budget - share, m, mask_blocks);
    return l;
  }
  const auto field_budget =
      static_cast<size_t>(static_cast<double>(budget) * static_cast<double>(f) / static_cast<double>(f + m));
  l.field_slots = BlockCache::slots_for_budget(field_budget, f, field_blocks);
  l.mask_slots = BlockCache::slots_for_budget(budget - field_budget, m, mask_blocks);
  return l;
}

// ResidentTiles' memory for this mask, or 0 when it is not tiled or has no records.
size_t mask_records_bytes(MaskDecoder& mask) {
  const MaskTileAccess* tiles = mask.tile_access();
  return tiles == nullptr ? 0 : ResidentTiles::memory_bytes(*tiles);
}

// A tiled mask is held whole (resident_tiles.h) when its records fit in the larger of what the
// slot layout gives the mask and half a nonzero budget, and the rest of the budget still holds
// one block of each section: the records are then taken from the budget first, and the slots
// laid out in what is left.
CacheLayout layout_of(const ContainerReader& c, MaskDecoder& mask, const BlockTiling& mask_units, bool has_sparse,
                      size_t resident, size_t budget) {
  const CacheLayout slots = slot_layout(c, mask_units, has_sparse, resident, budget);
  const size_t records = mask_records_bytes(mask);
  if (budget == 0 || records == 0 || records > std::max(slots.mask_slots * slots.mask_slot_bytes, budget / 2)) {
    return slots;
  }
  CacheLayout l = slot_layout(c, mask_units, has_sparse, resident, budget - records);
  if (l.field_slot_bytes + l.mask_slot_bytes > budget - records) return slots;
  l.mask_records = records;
  return l;
}

// Whatever the budget, the caches keep one slot of each section; a nonzero budget may be exceeded
// by that minimum only up to kMaxOverBudgetBlockBytes (cspz/limits.h).
Status check_budget(const CacheLayout& l, size_t budget) {
  const size_t minimum = l.field_slot_bytes + l.mask_slot_bytes;
  if (budget == 0 || minimum <= budget || minimum <= kMaxOverBudgetBlockBytes) return Status::ok();
  return Status::invalid_argument("one field block and one mask block take " + std::to_string(minimum) +
                                  " bytes decoded, more than ReaderOptions::cache_bytes (" + std::to_string(budget) +
                                  "); open with a budget of at least " + std::to_string(minimum) +
                                  ", or 0 for one block of each");
}

// The per-block classes the caches keep, or the tile directories a tiled codec binds.
size_t mask_class_bytes(const ContainerReader& c, MaskDecoder& mask) {
  if (MaskTileAccess* tiles = mask.tile_access()) return tiles->bind_bytes();
  return static_cast<size_t>(c.tiling(Section::kMask).block_count()) * sizeof(std::atomic<uint8_t>) +
         BlockCache::kSlotAlignment;
}

}  // namespace

ReaderMemory SectionCaches::memory(const ContainerReader& c, size_t budget, bool sparse, size_t scratches) {
  auto field = make_field_decoder(c);
  auto mask = make_mask_decoder(c);
  if (!field.is_ok() || !mask.is_ok()) return {};  // make() fails the same way
  const SparseFieldForm* form = sparse ? (*field)->sparse_form() : nullptr;
  const BlockTiling& units = mask_units(c, **mask);
  const CacheLayout l = layout_of(c, **mask, units, form != nullptr, resident_sparse_bytes(c, form), budget);
  if (!check_budget(l, budget).is_ok()) return {};
  return {.field_cache =
              BlockCache::memory_bytes(c.tiling(Section::kField).block_count(), l.field_slot_bytes, l.field_slots),
          .mask_cache = BlockCache::memory_bytes(units.block_count(), l.mask_slot_bytes, l.mask_slots) + l.mask_records,
          .mask_state = mask_class_bytes(c, **mask),
          .decode_scratch = DecodeScratchPool::memory_bytes(DecodeScratchPool::count_for(scratches), **field, **mask,
                                                            units.max_block_voxels())};
}

SectionCaches::SectionCaches(const ContainerReader& container, std::unique_ptr<FieldDecoder> field,
                             std::unique_ptr<MaskDecoder> mask, size_t budget_bytes, bool sparse, size_t resident_bytes,
                             size_t scratches, std::pmr::memory_resource* memory)
    : container_(container),
      field_decoder_(std::move(field)),
      mask_decoder_(std::move(mask)),
      sparse_(sparse ? field_decoder_->sparse_form() : nullptr),
      mask_classifier_(mask_decoder_->classifier()),
      mask_tiles_(mask_decoder_->tile_access()),
      mask_oracle_(mask_decoder_->voxel_oracle()),
      mask_units_(mask_units(container, *mask_decoder_)),
      mask_class_(mask_tiles_ != nullptr ? 0 : static_cast<size_t>(mask_tiling().block_count()), memory) {
  const CacheLayout l =
      layout_of(container, *mask_decoder_, mask_units_, sparse_ != nullptr, resident_bytes, budget_bytes);
  sparse_only_ = l.sparse_only;
  // A sparse-only slot is filled only as far as its form reaches, so it is not pre-faulted.
  field_cache_ = std::make_unique<BlockCache>(field_tiling().block_count(), l.field_slot_bytes, l.field_slots, memory,
                                              !l.sparse_only);
  mask_cache_ = std::make_unique<BlockCache>(mask_tiling().block_count(), l.mask_slot_bytes, l.mask_slots, memory);
  if (l.mask_records > 0) mask_records_ = std::make_unique<ResidentTiles>(*mask_tiles_, memory);
  scratch_pool_ = std::make_unique<DecodeScratchPool>(DecodeScratchPool::count_for(scratches), *field_decoder_,
                                                      *mask_decoder_, mask_tiling().max_block_voxels(), memory);
  for (auto& c : mask_class_) c.store(0, std::memory_order_relaxed);
}

Result<std::unique_ptr<SectionCaches>> SectionCaches::make(const ContainerReader& container, size_t budget_bytes,
                                                           bool sparse, size_t scratches,
                                                           std::pmr::memory_resource* memory) {
  CSPZ_ASSIGN_OR_RETURN(auto field, make_field_decoder(container));
  CSPZ_ASSIGN_OR_RETURN(auto mask, make_mask_decoder(container));
  const SparseFieldForm* form = sparse ? field->sparse_form() : nullptr;
  const size_t resident = resident_sparse_bytes(container, form);
  const CacheLayout l =
      layout_of(container, *mask, mask_units(container, *mask), form != nullptr, resident, budget_bytes);
  CSPZ_RETURN_IF_ERROR(check_budget(l, budget_bytes).with_context(container.file().name()));
  if (MaskTileAccess* tiles = mask->tile_access()) {
    // Every block is read (and its checksum checked) once, here; tiles are then read in place.
    const int64_t n = container.tiling(Section::kMask).block_count();
    std::vector<std::span<const uint8_t>> blocks(static_cast<size_t>(n));
    for (int64_t b = 0; b < n; ++b)
      CSPZ_RETURN_IF_ERROR(container.read_block(Section::kMask, b, nullptr, &blocks[static_cast<size_t>(b)]));
    CSPZ_RETURN_IF_ERROR(tiles->bind(blocks, memory).with_context(container.file().name()));
  }
  auto caches = std::make_unique<SectionCaches>(container, std::move(field), std::move(mask), budget_bytes, sparse,
                                                resident, scratches, memory);
  if (l.resident) {
    // The one field block, in sparse form, before the first query. resident_sparse_bytes read
    // its checksum and header; should the rest be damaged, the queries that ask it say so.
    FieldPin pin;
    (void)caches->pin_field(0, 1, &pin);
  }
  return caches;
}

Status SectionCaches::read(Section s, int64_t block, std::span<const uint8_t>* bytes) const {
  CSPZ_RETURN_IF_ERROR(container_.read_block(s, block, nullptr, bytes));
  bytes_read_.fetch_add(bytes->size(), std::memory_order_relaxed);
  return Status::ok();
}

float FieldPin::sparse_value(const Coord& voxel) const {
  Coord local{};
  for (int a = 0; a < rank_; ++a) local[a] = voxel[a] % (*edge_)[a];
  return static_cast<float>(sparse_->sparse_value(pin_.data(), local));
}

void FieldPin::copy_part(int rank, const IndexBox& part, const IndexBox& block_box, const IndexBox& box,
                         float* out) const {
  if (sparse_ == nullptr) {
    copy_box_part(rank, part, block_box, reinterpret_cast<const float*>(pin_.data()), box, out);
    return;
  }
  for_each_box_run(rank, part, block_box, box, [&](int64_t, int64_t dst, int64_t run, const Coord& at) {
    Coord local{};
    for (int a = 0; a < rank; ++a) local[a] = at[a] - block_box.lo[a];
    for (int64_t i = 0; i < run; ++i, ++local[rank - 1]) {
      out[dst + i] = static_cast<float>(sparse_->sparse_value(pin_.data(), local));
    }
  });
}

Status SectionCaches::pin_field(int64_t block, uint64_t asked, FieldPin* pin) const {
  const uint64_t voxels = static_cast<uint64_t>(field_tiling().block_voxels(block));
  const bool decoded_fits = !sparse_only_;
  // Sparse when terms x asked < voxels; always, when a decoded block does not fit.
  const auto load_with = [&](uint64_t max_sparse_terms) {
    return [this, block, max_sparse_terms, voxels](std::span<uint8_t> slot, uint8_t* tag) {
      std::span<const uint8_t> bytes;
      CSPZ_RETURN_IF_ERROR(read(Section::kField, block, &bytes));
      const DecodeScratchPool::Lease scratch = scratch_pool_->borrow();
      if (sparse_ == nullptr) {
        *tag = static_cast<uint8_t>(BlockForm::kDecoded);
        const std::span<float> out(reinterpret_cast<float*>(slot.data()), static_cast<size_t>(voxels));
        return field_decoder_->decode_block_with(block, bytes, out, scratch.field())
            .with_context(container_.file().name());
      }
      BlockForm form = BlockForm::kDecoded;
      CSPZ_RETURN_IF_ERROR(sparse_->load_block(block, bytes, max_sparse_terms, slot, scratch.field(), &form)
                               .with_context(container_.file().name()));
      if (form == BlockForm::kSparse) sparse_loads_.fetch_add(1, std::memory_order_relaxed);
      *tag = static_cast<uint8_t>(form);
      return Status::ok();
    };
  };
  const uint64_t ask = std::max<uint64_t>(asked, 1);
  const uint64_t max_terms = decoded_fits ? (voxels - 1) / ask : std::numeric_limits<uint64_t>::max();
  CSPZ_RETURN_IF_ERROR(field_cache_->pin(block, load_with(max_terms), &pin->pin_));
  pin->sparse_ = nullptr;
  if (pin->pin_.tag() != static_cast<uint8_t>(BlockForm::kSparse)) return Status::ok();
  pin->rank_ = field_tiling().rank();
  pin->edge_ = &field_tiling().edge();
  pin->sparse_ = sparse_;
  if (!decoded_fits) return Status::ok();
  const uint64_t total = pin->pin_.add_asked(ask);
  if (sparse_->sparse_terms(pin->pin_.data()) * total < voxels) return Status::ok();
  bool reloaded = false;
  CSPZ_RETURN_IF_ERROR(field_cache_->reload(&pin->pin_, load_with(0), &reloaded));
  if (reloaded) pin->sparse_ = nullptr;
  return Status::ok();
}

Status SectionCaches::copy_field_part(int64_t block, const IndexBox& part, const IndexBox& block_box,
                                      const IndexBox& box, float* out, FieldPin* pin) const {
  const int rank = field_tiling().rank();
  const auto asked = static_cast<uint64_t>(part.voxels(rank));
  CSPZ_RETURN_IF_ERROR(pin_field(block, asked, pin));
  const auto voxels = static_cast<uint64_t>(field_tiling().block_voxels(block));
  if (sparse_only_ && pin->sparse_ != nullptr && sparse_->sparse_terms(pin->pin_.data()) * asked >= voxels) {
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(read(Section::kField, block, &bytes));
    std::vector<float> decoded(static_cast<size_t>(voxels));
    const DecodeScratchPool::Lease scratch = scratch_pool_->borrow();
    CSPZ_RETURN_IF_ERROR(field_decoder_->decode_block_with(block, bytes, decoded, scratch.field())
                             .with_context(container_.file().name()));
    copy_box_part(rank, part, block_box, decoded.data(), box, out);
    return Status::ok();
  }
  pin->copy_part(rank, part, block_box, box, out);
  return Status::ok();
}

Status SectionCaches::pin_mask(int64_t block, BlockCache::Pin* pin) const {
  return mask_cache_->pin(
      block,
      [&](std::span<uint8_t> slot) {
        if (mask_tiles_ != nullptr) {
          const DecodeScratchPool::Lease scratch = scratch_pool_->borrow();
          const auto n = static_cast<size_t>(mask_units_.block_voxels(block));
          return mask_tiles_->decode_tile_with(block, slot.first(n), scratch.mask())
              .with_context(container_.file().name());
        }
        std::span<const uint8_t> bytes;
        CSPZ_RETURN_IF_ERROR(read(Section::kMask, block, &bytes));
        const auto n = static_cast<size_t>(mask_tiling().block_voxels(block));
        const DecodeScratchPool::Lease scratch = scratch_pool_->borrow();
        return mask_decoder_->decode_block_with(block, bytes, slot.first(n), scratch.mask())
            .with_context(container_.file().name());
      },
      pin);
}

Status SectionCaches::forbidden_voxel(const Coord& voxel, BlockCache::Pin* pin, bool* forbidden) const {
  if (mask_oracle_ != nullptr) {
    *forbidden = mask_oracle_->forbidden_voxel(voxel);
    return Status::ok();
  }
  if (mask_tiles_ != nullptr) {
    const MaskBlockClass cls = mask_tiles_->voxel_class(voxel);
    if (cls != MaskBlockClass::kMixed) {
      *forbidden = cls == MaskBlockClass::kAllForbidden;
      return Status::ok();
    }
  }
  if (mask_records_ != nullptr) {
    // A voxel of a mixed cell: from its tile's record once held; else from the tile decoded,
    // whose record is then held.
    const int64_t tile = mask_units_.block_of_voxel(voxel);
    if (const uint8_t* record = mask_records_->record(tile)) {
      *forbidden = mask_tiles_->record_forbidden(tile, record, voxel);
      return Status::ok();
    }
    const BlockSpot spot = locate_voxel(mask_units_, voxel);
    CSPZ_RETURN_IF_ERROR(pin_mask(spot.block, pin));
    const auto n = static_cast<size_t>(mask_units_.block_voxels(spot.block));
    CSPZ_RETURN_IF_ERROR(mask_records_->hold(spot.block, std::span<const uint8_t>(pin->data(), n))
                             .with_context(container_.file().name()));
    *forbidden = pin->data()[spot.offset] != 0;
    return Status::ok();
  }
  const BlockSpot spot = locate_voxel(mask_units_, voxel);
  int uniform = -1;
  CSPZ_RETURN_IF_ERROR(mask_uniform(spot.block, &uniform));
  if (uniform >= 0) {
    *forbidden = uniform == 1;
    return Status::ok();
  }
  CSPZ_RETURN_IF_ERROR(pin_mask(spot.block, pin));
  *forbidden = pin->data()[spot.offset] != 0;
  return Status::ok();
}

Status SectionCaches::mask_uniform(int64_t block, int* uniform) const {
  *uniform = -1;
  if (mask_tiles_ != nullptr) {
    const MaskBlockClass cls = mask_tiles_->tile_class(block);
    if (cls != MaskBlockClass::kMixed) *uniform = cls == MaskBlockClass::kAllForbidden ? 1 : 0;
    return Status::ok();
  }
  if (mask_classifier_ == nullptr) return Status::ok();
  auto& entry = mask_class_[static_cast<size_t>(block)];
  uint8_t known = entry.load(std::memory_order_relaxed);
  if (known == 0) {
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(read(Section::kMask, block, &bytes));
    const Result<MaskBlockClass> cls = mask_classifier_->block_class(block, bytes);
    if (!cls.is_ok()) return cls.status().with_context(container_.file().name());
    known = static_cast<uint8_t>(1 + static_cast<uint8_t>(*cls));
    entry.store(known, std::memory_order_relaxed);
  }
  const auto cls = static_cast<MaskBlockClass>(known - 1);
  if (cls == MaskBlockClass::kAllFree) *uniform = 0;
  if (cls == MaskBlockClass::kAllForbidden) *uniform = 1;
  return Status::ok();
}

size_t SectionCaches::cache_bytes() const {
  return field_cache_->slot_bytes() * field_cache_->slot_count() +
         mask_cache_->slot_bytes() * mask_cache_->slot_count() +
         (mask_records_ != nullptr ? ResidentTiles::memory_bytes(*mask_tiles_) : 0);
}

}  // namespace cspz::detail
