// The codec registry: one line per codec and section. A new codec adds its line here.
#include <string>

#include "codec/dct_field_decoder.h"
#include "codec/tt_field_decoder.h"
#include "container/raw_codec.h"
#include "cspz/codec.h"
#include "mask/mask_codec_entries.h"

namespace cspz {

namespace {

// Whether a codec's section stores every block of its tiling or none (doc/format.md).
enum class Blocks : bool { kNone = false, kEvery = true };

template <typename Decoder>
struct CodecEntry {
  const char* name;
  uint32_t id;
  Blocks blocks;
  Result<std::unique_ptr<Decoder>> (*make)(const DecoderContext&);
};

constexpr CodecEntry<FieldDecoder> kFieldCodecs[] = {
    {detail::kRawCodecName, detail::kRawFieldCodecId, Blocks::kEvery, &detail::make_raw_field_decoder},
    {kDctCodecName, detail::kDctFieldCodecId, Blocks::kEvery, &detail::make_dct_field_decoder},
    {detail::kTtCodecName, detail::kTtFieldCodecId, Blocks::kEvery, &detail::make_tt_field_decoder},
};

constexpr CodecEntry<MaskDecoder> kMaskCodecs[] = {
    {detail::kRawCodecName, detail::kRawMaskCodecId, Blocks::kEvery, &detail::make_raw_mask_decoder},
    {"mask-lossless", detail::kLosslessMaskCodecId, Blocks::kEvery, &detail::make_lossless_mask_decoder},
    {"mask-conservative", detail::kConservativeMaskCodecId, Blocks::kEvery, &detail::make_conservative_mask_decoder},
    {"mask-hull", detail::kHullMaskCodecId, Blocks::kEvery, &detail::make_hull_mask_decoder},
    {"mask-analytic", detail::kAnalyticMaskCodecId, Blocks::kNone, &detail::make_analytic_mask_decoder},
};

template <typename Decoder, size_t N>
Result<std::unique_ptr<Decoder>> make_decoder(const CodecEntry<Decoder> (&codecs)[N], const DecoderContext& ctx) {
  const SectionLayout& layout = ctx.metadata.section(ctx.section);
  const std::string what = std::string(section_name(ctx.section)) + " codec '" + layout.codec + "' (id " +
                           std::to_string(layout.codec_id) + ")";
  for (const auto& c : codecs) {
    if (c.id != layout.codec_id) continue;
    if (layout.codec != c.name)
      return Status::corruption(what + ": id " + std::to_string(c.id) + " is '" + c.name + "'");
    if (ctx.stores_blocks != (c.blocks == Blocks::kEvery)) {
      return Status::corruption(what + (ctx.stores_blocks
                                            ? ": the section holds blocks, the codec stores none"
                                            : ": the section holds no blocks, the codec needs every one"));
    }
    return c.make(ctx);
  }
  return Status::unsupported(what + " is not known to this cspz");
}

template <typename Decoder, size_t N>
Result<uint32_t> find_id(const CodecEntry<Decoder> (&codecs)[N], Section s, std::string_view name) {
  for (const auto& c : codecs) {
    if (name == c.name) return c.id;
  }
  return Status::not_found(std::string("no ") + section_name(s) + " codec named '" + std::string(name) + "'");
}

}  // namespace

Result<std::unique_ptr<FieldDecoder>> make_field_decoder(const DecoderContext& ctx) {
  return make_decoder(kFieldCodecs, ctx);
}
Result<std::unique_ptr<MaskDecoder>> make_mask_decoder(const DecoderContext& ctx) {
  return make_decoder(kMaskCodecs, ctx);
}

Result<std::unique_ptr<FieldDecoder>> make_field_decoder(const ContainerReader& reader) {
  return make_field_decoder(DecoderContext{reader.metadata(), Section::kField, reader.tiling(Section::kField),
                                           reader.stores_blocks(Section::kField)});
}

Result<std::unique_ptr<MaskDecoder>> make_mask_decoder(const ContainerReader& reader) {
  return make_mask_decoder(DecoderContext{reader.metadata(), Section::kMask, reader.tiling(Section::kMask),
                                          reader.stores_blocks(Section::kMask)});
}

Result<uint32_t> codec_id_of(Section section, std::string_view name) {
  return section == Section::kField ? find_id(kFieldCodecs, section, name) : find_id(kMaskCodecs, section, name);
}

}  // namespace cspz
