// Small .cspz files with the DCT field codec and a coded mask, written in memory, and what the
// reader's answers on them are compared with.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cspz/box_decoder.h"
#include "cspz/codec.h"
#include "cspz/compressor.h"
#include "cspz/container.h"
#include "cspz/file.h"
#include "cspz/mask.h"

namespace cspz::test {

// A smooth field (as a DCT codec expects: an irregular one would store nearly raw blocks).
inline void make_smooth(SampledSpace* s) {
  for (int64_t i = 0; i < s->grid.size(); ++i) {
    const Coord c = s->grid.voxel_of(i);
    double v = 0.3;
    for (int a = 0; a < s->grid.rank(); ++a) v += std::sin(0.12 * static_cast<double>(c[a]) + a) * (1.0 + 0.2 * a);
    s->field[static_cast<size_t>(i)] = static_cast<float>(v);
  }
}

// `s` with `options`' field codec and the mask `mask` (encoded from `s`), written with
// `tool_version` (empty: this build's).
inline std::vector<uint8_t> pack_space(const SampledSpace& s, const CompressOptions& options, const EncodedMask& mask,
                                       const std::string& tool_version = {}) {
  std::vector<uint8_t> bytes;
  auto writer = ContainerWriter::create(std::make_unique<MemoryAppendFile>(&bytes)).value();
  FieldSectionSink sink(*writer);
  const Result<CompressResult> field = compress_field(s, options, sink);
  if (!field) return {};
  for (size_t b = 0; b < mask.blocks.size(); ++b) {
    if (!writer->append_block(Section::kMask, static_cast<int64_t>(b), mask.blocks[b]).is_ok()) return {};
  }
  ContainerMetadata m;
  m.grid = s.grid;
  m.info = s.info;
  m.robot_json = s.robot_json;
  m.forbidden_fraction = s.forbidden_fraction();
  m.tool_version = tool_version;
  const auto edges_of = [](const BlockTiling& t) {
    return std::vector<int64_t>(t.edge().begin(), t.edge().begin() + t.rank());
  };
  m.section(Section::kField) = {field->codec, codec_id_of(Section::kField, field->codec).value(),
                                edges_of(field->tiling), field->codec_params};
  const std::string mask_codec(mask_codec_name(mask.scheme));
  m.section(Section::kMask) = {mask_codec, codec_id_of(Section::kMask, mask_codec).value(), edges_of(mask.tiling),
                               mask.metadata};
  if (!writer->commit(m).is_ok()) return {};
  return bytes;
}

// `s` with field codec `codec` at `rate` (max error 1e-3 unless given) and field edge `edge`
// (empty: whole axes), and the lossless mask codec with blocks of `mask_edge` holding tiles of
// `mask_tile` (empty: one tile a block, so that the tests can count mask blocks decoded).
inline std::vector<uint8_t> pack_coded(const SampledSpace& s, FieldCodec codec, std::vector<int64_t> edge,
                                       std::vector<int64_t> mask_edge, std::vector<int64_t> mask_tile = {},
                                       RateControl rate = {RateMode::kMaxError, 1e-3}) {
  CompressOptions options;
  options.codec = codec;
  options.block_edge = std::move(edge);
  options.rate = rate;
  options.threads = 1;
  options.fill = std::nullopt;  // the smooth field is defined at forbidden voxels too
  MaskOptions mo;
  mo.tile_edge = mask_tile.empty() ? mask_edge : std::move(mask_tile);
  mo.block_edge = std::move(mask_edge);
  const Result<EncodedMask> mask = encode_mask(s, mo);
  return mask ? pack_space(s, options, *mask) : std::vector<uint8_t>();
}

// pack_coded with the DCT.
inline std::vector<uint8_t> pack_dct(const SampledSpace& s, std::vector<int64_t> edge, std::vector<int64_t> mask_edge,
                                     std::vector<int64_t> mask_tile = {}) {
  return pack_coded(s, FieldCodec::kDct, std::move(edge), std::move(mask_edge), std::move(mask_tile));
}

// The whole file decoded block by block by the container's decoders: what the reader must equal.
inline SampledSpace full_decode(const std::vector<uint8_t>& bytes) {
  auto c = ContainerReader::open(MemoryFile::borrowing(bytes)).value();
  return decode_space(*c).value();
}

}  // namespace cspz::test
