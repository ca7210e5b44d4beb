#include "mask/tile_directory.h"

#include "entropy/binary_range_coder.h"

namespace cspz::detail {

namespace {

// The directory's adaptive models, shared by encoder and decoder.
struct DirectoryModel {
  AdaptiveBit mixed[16];
  AdaptiveBit forbidden[16];
  AdaptiveUIntModel length;
};

// 0..2 the class of the tile before along `axis`, 3 none (the tile is at the chunk's face).
int class_before(int rank, const Coord& tiles, const Coord& at, int64_t index, int axis,
                 std::span<const MaskBlockClass> classes) {
  if (axis < 0 || at[axis] == 0) return 3;
  int64_t stride = 1;
  for (int a = rank - 1; a > axis; --a) stride *= tiles[a];
  return static_cast<int>(classes[static_cast<size_t>(index - stride)]);
}

// Calls fn(index, context) for every tile in C order, the context from the tiles before it.
template <typename Fn>
void for_each_tile(int rank, const Coord& tiles, std::span<const MaskBlockClass> classes, Fn&& fn) {
  Coord at{};
  int64_t count = 1;
  for (int a = 0; a < rank; ++a) count *= tiles[a];
  for (int64_t i = 0; i < count; ++i) {
    const int ctx =
        class_before(rank, tiles, at, i, rank - 1, classes) + 4 * class_before(rank, tiles, at, i, rank - 2, classes);
    if (!fn(i, ctx)) return;
    next_coord(rank, Coord{}, tiles, at);
  }
}

}  // namespace

Status decode_tile_directory(std::span<const uint8_t> bytes, int rank, const Coord& tiles,
                             std::span<MaskBlockClass> classes, std::span<uint32_t> sizes) {
  BinaryRangeDecoder dec(bytes);
  DirectoryModel m;
  bool ok = true;
  for_each_tile(rank, tiles, classes, [&](int64_t i, int ctx) {
    const auto k = static_cast<size_t>(i);
    sizes[k] = 0;
    if (dec.decode(m.mixed[ctx])) {
      classes[k] = MaskBlockClass::kMixed;
      ok = m.length.decode(dec, &sizes[k]);
    } else {
      classes[k] = dec.decode(m.forbidden[ctx]) ? MaskBlockClass::kAllForbidden : MaskBlockClass::kAllFree;
    }
    ok = ok && !dec.overrun();
    return ok;
  });
  if (!ok) return Status::corruption("mask tile directory ends before its tiles");
  return Status::ok();
}

std::vector<uint8_t> encode_tile_lengths(std::span<const uint32_t> sizes) {
  std::vector<uint8_t> out;
  BinaryRangeEncoder enc(&out);
  AdaptiveUIntModel length;
  for (const uint32_t s : sizes) length.encode(enc, s);
  enc.finish();
  return out;
}

}  // namespace cspz::detail
