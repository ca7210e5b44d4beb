// The public face of the mask codec: scheme names, defaults, and dispatch to the schemes.
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <memory_resource>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "core/name_table.h"
#include "core/parallel_for.h"
#include "cspz/mask.h"
#include "mask/analytic_mask_scheme.h"
#include "mask/coded_mask_scheme.h"
#include "mask/hull_mask_scheme.h"
#include "mask/mask_section_decoder.h"
#include "mask/tiled_mask_scheme.h"

namespace cspz {

namespace {

constexpr detail::NameTable<MaskScheme, 4> kSchemeNames{{{{MaskScheme::kLossless, "lossless"},
                                                          {MaskScheme::kConservative, "conservative"},
                                                          {MaskScheme::kHull, "hull"},
                                                          {MaskScheme::kAnalytic, "analytic"}}}};
constexpr detail::NameTable<MaskScheme, 4> kCodecNames{{{{MaskScheme::kLossless, "mask-lossless"},
                                                         {MaskScheme::kConservative, "mask-conservative"},
                                                         {MaskScheme::kHull, "mask-hull"},
                                                         {MaskScheme::kAnalytic, "mask-analytic"}}}};

// The default mask block's largest size: 12 Mi voxels (a decoded block of 12 MiB). The
// inchworm's 19-sample axes give blocks of 6.9 M voxels at rank 6 and 10 M at rank 7.
constexpr int64_t kDefaultBlockVoxels = int64_t{12} << 20;

Result<BlockTiling> mask_tiling(const Grid& grid, const MaskOptions& options) {
  // An analytic block is only what a region read evaluates at once: small, as a tile.
  const std::vector<int64_t> edge = !options.block_edge.empty()               ? options.block_edge
                                    : options.scheme == MaskScheme::kAnalytic ? detail::default_mask_tile_edge(grid)
                                                                              : default_mask_block_edge(grid);
  if (edge.size() != 1 && edge.size() != static_cast<size_t>(grid.rank())) {
    return Status::invalid_argument("MaskOptions::block_edge needs 1 or " + std::to_string(grid.rank()) +
                                    " values, got " + std::to_string(edge.size()));
  }
  // An edge larger than an axis makes that axis one block.
  std::vector<int64_t> clamped(static_cast<size_t>(grid.rank()));
  for (int a = 0; a < grid.rank(); ++a) {
    const int64_t e = edge.size() == 1 ? edge[0] : edge[static_cast<size_t>(a)];
    if (e < 1) return Status::invalid_argument("MaskOptions::block_edge must be at least 1");
    clamped[static_cast<size_t>(a)] = std::min(e, grid.axis(a).samples);
  }
  return BlockTiling::make(grid, clamped);
}

// Adds the voxels where `decoded` differs from `truth` to *e, under `mu`.
void count_errors(std::span<const uint8_t> truth, std::span<const uint8_t> decoded, std::mutex& mu, MaskErrors* e) {
  int64_t false_free = 0, false_forbidden = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    false_free += truth[i] > decoded[i];
    false_forbidden += truth[i] < decoded[i];
  }
  const std::lock_guard<std::mutex> lock(mu);
  e->measured_voxels += static_cast<int64_t>(truth.size());
  e->false_free += false_free;
  e->false_forbidden += false_forbidden;
}

// Tiles decoded by one task of measure_errors, in a scratch of its own.
constexpr int64_t kTilesPerTask = 64;

// Decodes every block, or every tile of a tiled scheme (on `threads` threads), and counts where
// the result differs from the true mask.
Status measure_errors(const SampledSpace& space, int threads, EncodedMask* enc) {
  MaskErrors& e = enc->errors;
  e = MaskErrors{};
  e.forbidden_voxels = std::count(space.forbidden.begin(), space.forbidden.end(), uint8_t{1});
  e.free_voxels = static_cast<int64_t>(space.forbidden.size()) - e.forbidden_voxels;
  CSPZ_ASSIGN_OR_RETURN(
      auto decoder, detail::MaskSectionDecoder::from_text(enc->metadata, enc->tiling, space.grid, space.robot_json));
  std::mutex mu;
  if (MaskTileAccess* tiles = decoder->tile_access()) {
    const std::vector<std::span<const uint8_t>> spans(enc->blocks.begin(), enc->blocks.end());
    CSPZ_RETURN_IF_ERROR(tiles->bind(spans, std::pmr::get_default_resource()));
    const BlockTiling& t = tiles->tiles();
    const int64_t tasks = (t.block_count() + kTilesPerTask - 1) / kTilesPerTask;
    return detail::parallel_for(tasks, threads, [&](int64_t task) -> Status {
      const size_t scratch_bytes = decoder->scratch_bytes();
      std::unique_ptr<uint8_t, decltype(&std::free)> scratch(
          static_cast<uint8_t*>(std::aligned_alloc(64, std::max<size_t>(64, (scratch_bytes + 63) / 64 * 64))),
          &std::free);
      if (!scratch) return Status::internal("no memory for a mask decoder's scratch");
      const std::span<uint8_t> work(scratch.get(), scratch_bytes);
      decoder->prepare_scratch(work);
      std::vector<uint8_t> truth, decoded;
      for (int64_t i = task * kTilesPerTask; i < std::min(t.block_count(), (task + 1) * kTilesPerTask); ++i) {
        truth.resize(static_cast<size_t>(t.block_voxels(i)));
        decoded.resize(truth.size());
        copy_box_out(space.grid, t.block_box(i), space.forbidden.data(), truth.data());
        CSPZ_RETURN_IF_ERROR(tiles->decode_tile_with(i, decoded, work));
        count_errors(truth, decoded, mu, &e);
      }
      return Status::ok();
    });
  }
  const std::vector<uint8_t> none;
  return detail::parallel_for(enc->tiling.block_count(), threads, [&](int64_t b) -> Status {
    std::vector<uint8_t> truth(static_cast<size_t>(enc->tiling.block_voxels(b))), decoded(truth.size());
    copy_box_out(space.grid, enc->tiling.block_box(b), space.forbidden.data(), truth.data());
    const auto& bytes = enc->blocks.empty() ? none : enc->blocks[static_cast<size_t>(b)];
    CSPZ_RETURN_IF_ERROR(decoder->decode_block(b, bytes, decoded));
    count_errors(truth, decoded, mu, &e);
    return Status::ok();
  });
}

}  // namespace

std::string_view mask_scheme_name(MaskScheme scheme) { return kSchemeNames.name(scheme); }

std::string_view mask_codec_name(MaskScheme scheme) { return kCodecNames.name(scheme); }

Result<MaskScheme> mask_scheme_from_name(std::string_view name) { return kSchemeNames.parse(name, "mask scheme"); }

std::vector<int64_t> default_mask_block_edge(const Grid& grid) {
  // The last axes, along which the walk's rows run, stay whole longest.
  return BlockTiling::halving_edges(grid, kDefaultBlockVoxels);
}

double MaskErrors::false_free_fraction() const {
  return forbidden_voxels > 0 ? static_cast<double>(false_free) / static_cast<double>(forbidden_voxels) : 0.0;
}
double MaskErrors::false_forbidden_fraction() const {
  return free_voxels > 0 ? static_cast<double>(false_forbidden) / static_cast<double>(free_voxels) : 0.0;
}

int64_t EncodedMask::block_bytes() const {
  int64_t n = 0;
  for (const auto& b : blocks) n += static_cast<int64_t>(b.size());
  return n;
}

int64_t EncodedMask::total_bytes() const { return block_bytes() + static_cast<int64_t>(metadata.size()); }

Result<EncodedMask> encode_analytic_mask(const Grid& grid, std::string_view robot_json,
                                         const std::vector<int64_t>& block_edge) {
  MaskOptions options;
  options.scheme = MaskScheme::kAnalytic;
  options.block_edge = block_edge;
  CSPZ_ASSIGN_OR_RETURN(const BlockTiling tiling, mask_tiling(grid, options));
  return detail::encode_analytic_mask(grid, robot_json, tiling);
}

Result<EncodedMask> encode_mask(const SampledSpace& space, const MaskOptions& options) {
  CSPZ_RETURN_IF_ERROR(space.validate());
  if (options.budget_bytes < 0) return Status::invalid_argument("MaskOptions::budget_bytes must not be negative");
  if (!(options.max_free_loss >= 0.0 && options.max_free_loss <= 1.0)) {
    return Status::invalid_argument("MaskOptions::max_free_loss (fraction of free space lost) must lie in [0, 1]");
  }
  CSPZ_ASSIGN_OR_RETURN(BlockTiling tiling, mask_tiling(space.grid, options));
  if (!options.tile_edge.empty() && options.scheme != MaskScheme::kLossless)
    return Status::invalid_argument("MaskOptions::tile_edge applies to the lossless scheme only");
  if (options.tile_edge.size() > 1 && options.tile_edge.size() != static_cast<size_t>(space.grid.rank())) {
    return Status::invalid_argument("MaskOptions::tile_edge needs 1 or " + std::to_string(space.grid.rank()) +
                                    " values, got " + std::to_string(options.tile_edge.size()));
  }
  const std::vector<int64_t> tile_edge =
      options.tile_edge.empty() ? detail::default_mask_tile_edge(space.grid) : options.tile_edge;
  Result<EncodedMask> enc = Status::internal("mask scheme not dispatched");
  switch (options.scheme) {
    case MaskScheme::kLossless: {
      std::vector<int64_t> edge(tiling.edge().begin(), tiling.edge().begin() + space.grid.rank());
      CSPZ_ASSIGN_OR_RETURN(tiling, detail::tiled_chunk_tiling(space.grid, edge, tile_edge));
      enc = detail::encode_tiled_mask(space, tiling, tile_edge, options.threads);
      break;
    }
    case MaskScheme::kConservative:
      enc = detail::encode_coded_mask(space, tiling, options);
      break;
    case MaskScheme::kAnalytic:
      enc = detail::encode_analytic_mask(space.grid, space.robot_json, tiling);
      break;
    case MaskScheme::kHull:
      return detail::encode_hull_mask(space, tiling, options.hull);
  }
  if (!enc) return enc.status();
  // The hull encoder measures its own errors (on a sample for large grids: its decode is slow).
  if (options.scheme != MaskScheme::kHull) CSPZ_RETURN_IF_ERROR(measure_errors(space, options.threads, &enc.value()));
  if (options.scheme != MaskScheme::kHull && enc->errors.false_free != 0) {
    return Status::internal("mask scheme " + std::string(mask_scheme_name(options.scheme)) +
                            " called a forbidden voxel free");
  }
  if (options.scheme == MaskScheme::kLossless && enc->errors.false_forbidden != 0) {
    return Status::internal("lossless mask did not round-trip");
  }
  return enc;
}

namespace detail {

Status check_mask_codec_version(JsonFields& fields, std::string_view scheme, int64_t reads,
                                std::string_view reads_text) {
  CSPZ_ASSIGN_OR_RETURN(const int64_t version, fields.int64("codec_version"));
  if (version == reads) return Status::ok();
  return Status::unsupported(std::string(scheme) + " mask codec version " + std::to_string(version) +
                             " is not supported (this build reads " + std::string(reads_text) +
                             (version < reads ? "; compress the space again" : "") + ")");
}

Status check_mask_rank(JsonFields& fields, int rank) {
  CSPZ_ASSIGN_OR_RETURN(const int64_t r, fields.int64("rank"));
  if (r != rank) return Status::corruption("mask metadata rank differs from the tiling's");
  return Status::ok();
}

Result<std::unique_ptr<MaskSectionDecoder>> MaskSectionDecoder::make(const nlohmann::json& metadata,
                                                                     const BlockTiling& tiling, const Grid& grid,
                                                                     std::string_view robot_json) {
  if (!metadata.is_object()) return Status::corruption("mask metadata is not a JSON object");
  JsonFields fields = JsonFields::metadata(metadata, kMaskParamsPath);
  CSPZ_ASSIGN_OR_RETURN(const std::string name, fields.string("scheme"));
  Result<MaskScheme> scheme = mask_scheme_from_name(name);
  if (!scheme) return Status::unsupported("mask section: " + scheme.status().message());
  switch (*scheme) {
    case MaskScheme::kLossless: {
      // Versions 4, 5 and 6 are tiled (that decoder rejects newer ones); the decoder of version 3's
      // whole blocks reads older files (and rejects older versions).
      int version = 0;
      fields.optional_int("codec_version", &version);
      if (version >= 4) return make_tiled_mask_decoder(metadata, tiling, grid);
      return make_coded_mask_decoder(*scheme, metadata, tiling);
    }
    case MaskScheme::kConservative:
      return make_coded_mask_decoder(*scheme, metadata, tiling);
    case MaskScheme::kAnalytic:
      return make_analytic_mask_decoder(metadata, tiling, grid, robot_json);
    case MaskScheme::kHull:
      return make_hull_mask_decoder(metadata, tiling);
  }
  return Status::internal("mask scheme not dispatched");
}

Result<std::unique_ptr<MaskSectionDecoder>> MaskSectionDecoder::from_text(std::string_view metadata,
                                                                          const BlockTiling& tiling, const Grid& grid,
                                                                          std::string_view robot_json) {
  const nlohmann::json j = nlohmann::json::parse(metadata, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::corruption("mask metadata is not JSON");
  return make(j, tiling, grid, robot_json);
}

}  // namespace detail

}  // namespace cspz
