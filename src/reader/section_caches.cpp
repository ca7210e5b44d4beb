#include "reader/section_caches.h"

namespace cspz::detail {

namespace {

size_t field_slot_bytes(const ContainerReader& c) {
  return static_cast<size_t>(c.tiling(Section::kField).max_block_voxels()) * sizeof(float);
}
size_t mask_slot_bytes(const ContainerReader& c) {
  return static_cast<size_t>(c.tiling(Section::kMask).max_block_voxels());
}

// The budget splits in proportion to the two sections' block sizes, so both keep about the
// same number of blocks (a query needs the field and the mask of the same place).
struct SlotCounts {
  size_t field;
  size_t mask;
};
SlotCounts slot_counts(const ContainerReader& c, size_t budget) {
  const double f = static_cast<double>(field_slot_bytes(c)), m = static_cast<double>(mask_slot_bytes(c));
  const auto field_budget = static_cast<size_t>(static_cast<double>(budget) * f / (f + m));
  return {BlockCache::slots_for_budget(field_budget, field_slot_bytes(c), c.tiling(Section::kField).block_count()),
          BlockCache::slots_for_budget(budget - field_budget, mask_slot_bytes(c), c.tiling(Section::kMask).block_count())};
}

}  // namespace

size_t SectionCaches::memory_bytes(const ContainerReader& c, size_t budget) {
  const SlotCounts n = slot_counts(c, budget);
  return BlockCache::memory_bytes(c.tiling(Section::kField).block_count(), field_slot_bytes(c), n.field) +
         BlockCache::memory_bytes(c.tiling(Section::kMask).block_count(), mask_slot_bytes(c), n.mask);
}

SectionCaches::SectionCaches(const ContainerReader& container, std::unique_ptr<FieldDecoder> field,
                             std::unique_ptr<MaskDecoder> mask, size_t budget_bytes, std::pmr::memory_resource* memory)
    : container_(container), field_decoder_(std::move(field)), mask_decoder_(std::move(mask)) {
  const SlotCounts n = slot_counts(container, budget_bytes);
  field_cache_ = std::make_unique<BlockCache>(field_tiling().block_count(), field_slot_bytes(container), n.field, memory);
  mask_cache_ = std::make_unique<BlockCache>(mask_tiling().block_count(), mask_slot_bytes(container), n.mask, memory);
}

Result<std::unique_ptr<SectionCaches>> SectionCaches::make(const ContainerReader& container, size_t budget_bytes,
                                                           std::pmr::memory_resource* memory) {
  CSPZ_ASSIGN_OR_RETURN(auto field, make_field_decoder(container));
  CSPZ_ASSIGN_OR_RETURN(auto mask, make_mask_decoder(container));
  return std::make_unique<SectionCaches>(container, std::move(field), std::move(mask), budget_bytes, memory);
}

Status SectionCaches::read(Section s, int64_t block, std::span<const uint8_t>* bytes) const {
  CSPZ_RETURN_IF_ERROR(container_.read_block(s, block, nullptr, bytes));
  bytes_read_.fetch_add(bytes->size(), std::memory_order_relaxed);
  return Status::ok();
}

Status SectionCaches::pin_field(int64_t block, BlockCache::Pin* pin) const {
  return field_cache_->pin(block, [&](std::span<uint8_t> slot) {
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(read(Section::kField, block, &bytes));
    const auto n = static_cast<size_t>(field_tiling().block_voxels(block));
    Status st = field_decoder_->decode_block(block, bytes, std::span<float>(reinterpret_cast<float*>(slot.data()), n));
    return st.with_context(container_.file().name());
  }, pin);
}

Status SectionCaches::pin_mask(int64_t block, BlockCache::Pin* pin) const {
  return mask_cache_->pin(block, [&](std::span<uint8_t> slot) {
    std::span<const uint8_t> bytes;
    CSPZ_RETURN_IF_ERROR(read(Section::kMask, block, &bytes));
    const auto n = static_cast<size_t>(mask_tiling().block_voxels(block));
    return mask_decoder_->decode_block(block, bytes, slot.first(n)).with_context(container_.file().name());
  }, pin);
}

size_t SectionCaches::cache_bytes() const {
  return field_cache_->slot_bytes() * field_cache_->slot_count() + mask_cache_->slot_bytes() * mask_cache_->slot_count();
}

}  // namespace cspz::detail
