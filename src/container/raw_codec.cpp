#include "container/raw_codec.h"

#include <string>

#include "io/little_endian.h"

namespace cspz::detail {

namespace {

std::string block_name(Section s, int64_t block) {
  return std::string(section_name(s)) + " block " + std::to_string(block);
}

Status check_size(Section s, int64_t block, size_t got, size_t want) {
  if (got == want) return Status::ok();
  return Status::corruption(block_name(s, block) + ": " + std::to_string(got) + " bytes, raw needs " +
                            std::to_string(want));
}

class RawFieldDecoder final : public FieldDecoder {
 public:
  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<float> out) const override {
    CSPZ_RETURN_IF_ERROR(check_size(Section::kField, block, bytes.size(), out.size() * 4));
    for (size_t i = 0; i < out.size(); ++i) out[i] = get_f32(&bytes[4 * i]);
    return Status::ok();
  }
};

class RawMaskDecoder final : public MaskDecoder {
 public:
  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const override {
    CSPZ_RETURN_IF_ERROR(check_size(Section::kMask, block, bytes.size(), (out.size() + 7) / 8));
    for (size_t i = 0; i < out.size(); ++i) out[i] = (bytes[i / 8] >> (i % 8)) & 1;
    if (out.size() % 8 != 0 && (bytes.back() >> (out.size() % 8)) != 0) {
      return Status::corruption(block_name(Section::kMask, block) + ": padding bits are set");
    }
    return Status::ok();
  }
};

}  // namespace

void encode_raw_field_block(std::span<const float> voxels, std::vector<uint8_t>* out) {
  out->assign(voxels.size() * 4, 0);
  for (size_t i = 0; i < voxels.size(); ++i) put_f32(&(*out)[4 * i], voxels[i]);
}

void encode_raw_mask_block(std::span<const uint8_t> voxels, std::vector<uint8_t>* out) {
  out->assign((voxels.size() + 7) / 8, 0);
  for (size_t i = 0; i < voxels.size(); ++i) (*out)[i / 8] |= static_cast<uint8_t>(voxels[i] << (i % 8));
}

Result<std::unique_ptr<FieldDecoder>> make_raw_field_decoder(const DecoderContext& /*ctx*/) {
  return std::unique_ptr<FieldDecoder>(std::make_unique<RawFieldDecoder>());
}

Result<std::unique_ptr<MaskDecoder>> make_raw_mask_decoder(const DecoderContext& /*ctx*/) {
  return std::unique_ptr<MaskDecoder>(std::make_unique<RawMaskDecoder>());
}

}  // namespace cspz::detail
