#include "mask/coded_mask_scheme.h"

#include <algorithm>
#include <string>

#include "mask/coarse_block.h"
#include "mask/mask_block_class.h"
#include "mask/mask_context_model.h"
#include "mask/mixed_block_coder.h"

namespace cspz::detail {

namespace {

// Version 3: missing neighbours read as the first present one, the face bit in the secondary
// context, up to 20 offsets, the refining stage after the mixer. Versions 1 (one primed model
// per context) and 2 (the mix without those) are no longer read.
constexpr int kCodecVersion = 3;

// The bytes of one block at a coarsening level (level 0: exact), in the scheme's format.
std::vector<uint8_t> block_bytes_at(MaskScheme scheme, const MaskContextModel& model, const Coord& shape,
                                    std::span<const uint8_t> voxels, int level) {
  const int rank = model.tmpl.rank;
  const std::vector<uint8_t> coarse =
      level == 0 ? std::vector<uint8_t>(voxels.begin(), voxels.end()) : coarsen_block(rank, shape, voxels, level);
  const MaskBlockClass cls = mask_voxels_class(coarse);
  std::vector<uint8_t> out{static_cast<uint8_t>(cls)};
  if (cls != MaskBlockClass::kMixed) return out;
  if (scheme == MaskScheme::kConservative) out.push_back(static_cast<uint8_t>(level));
  encode_mixed_block(model.tmpl, coarse_shape(rank, shape, level), coarse, model.primary_p0, &out);
  return out;
}

// One option for a block in the conservative search.
struct LevelChoice {
  std::vector<uint8_t> bytes;
  int64_t lost = 0;  // free voxels it calls forbidden
};

class CodedMaskDecoder final : public MaskSectionDecoder {
 public:
  CodedMaskDecoder(MaskScheme scheme, MaskContextModel model, BlockTiling tiling)
      : scheme_(scheme), model_(std::move(model)), tiling_(std::move(tiling)) {}

  MaskScheme scheme() const override { return scheme_; }

  Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t> bytes) const override {
    return read_mask_block_class(block, tiling_.block_count(), bytes);
  }

  Status decode_block(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out) const override {
    std::vector<uint8_t> coarse(scheme_ == MaskScheme::kLossless ? 0 : static_cast<size_t>(tiling_.max_block_voxels()));
    return decode(block, bytes, out, nullptr, coarse);
  }

  // The scratch: a predictor and its tables, then (conservative) room for a coarsened block.
  size_t scratch_bytes() const override {
    return predictor_bytes() + (scheme_ == MaskScheme::kLossless ? 0 : static_cast<size_t>(tiling_.max_block_voxels()));
  }
  void prepare_scratch(std::span<uint8_t> scratch) const override { MixedBlockPredictor::place(scratch, offsets()); }
  Status decode_block_with(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out,
                           std::span<uint8_t> scratch) const override {
    return decode(block, bytes, out, MixedBlockPredictor::placed(scratch), scratch.subspan(predictor_bytes()));
  }

 private:
  int offsets() const { return static_cast<int>(model_.tmpl.offsets.size()); }
  size_t predictor_bytes() const { return MixedBlockPredictor::placed_bytes(offsets()); }

  // `predictor`: the caller's, or nullptr for the thread's; `coarse`: room for a coarsened block.
  Status decode(int64_t block, std::span<const uint8_t> bytes, std::span<uint8_t> out, MixedBlockPredictor* predictor,
                std::span<uint8_t> coarse_memory) const {
    const auto mixed = [&](const Coord& shape, std::span<const uint8_t> code, std::span<uint8_t> to) {
      return predictor ? decode_mixed_block(model_.tmpl, shape, code, model_.primary_p0, to, predictor)
                       : decode_mixed_block(model_.tmpl, shape, code, model_.primary_p0, to);
    };
    CSPZ_ASSIGN_OR_RETURN(const MaskBlockClass cls, block_class(block, bytes));
    const Coord shape = tiling_.block_shape(block);
    const auto n = static_cast<size_t>(tiling_.block_voxels(block));
    if (out.size() < n) return Status::invalid_argument("mask block output holds fewer voxels than the block");
    if (cls != MaskBlockClass::kMixed) {
      std::fill(out.begin(), out.begin() + static_cast<long>(n), cls == MaskBlockClass::kAllForbidden ? 1 : 0);
      return Status::ok();
    }
    // The block's name is built only for an error: a decode allocates nothing.
    const auto named = [block](Status st) {
      return st.is_ok() ? st : st.with_context("mask block " + std::to_string(block));
    };
    if (scheme_ == MaskScheme::kLossless) return named(mixed(shape, bytes.subspan(1), out));
    if (bytes.size() < 2 || bytes[1] > coarsest_level(tiling_.rank(), shape))
      return named(Status::corruption("bad coarsening level"));
    const int level = bytes[1];
    if (level == 0) return named(mixed(shape, bytes.subspan(2), out));
    const Coord cshape = coarse_shape(tiling_.rank(), shape, level);
    int64_t cn = 1;
    for (int a = 0; a < tiling_.rank(); ++a) cn *= cshape[a];
    const std::span<uint8_t> coarse = coarse_memory.first(static_cast<size_t>(cn));
    CSPZ_RETURN_IF_ERROR(named(mixed(cshape, bytes.subspan(2), coarse)));
    expand_block(tiling_.rank(), shape, level, coarse, out);
    return Status::ok();
  }

  MaskScheme scheme_;
  MaskContextModel model_;
  BlockTiling tiling_;
};

// Chooses per mixed block a coarsening level: the cheapest set of choices whose lost free
// voxels stay within the tolerance, or, with a budget, the least loss that fits the budget.
// Greedy: repeatedly take the move (one block to a coarser level) that saves the most bytes
// per lost free voxel.
Status choose_levels(const MaskOptions& options, int64_t free_voxels, int64_t fixed_bytes,
                     const std::vector<std::vector<LevelChoice>>& choices, std::vector<size_t>* pick) {
  int64_t total = fixed_bytes, lost = 0;
  for (size_t b = 0; b < choices.size(); ++b) total += static_cast<int64_t>(choices[b][0].bytes.size());
  const auto max_lost = static_cast<int64_t>(options.max_free_loss * static_cast<double>(free_voxels));
  for (;;) {
    if (options.budget_bytes > 0 && total <= options.budget_bytes) return Status::ok();
    double best_ratio = -1;
    size_t best_b = 0, best_l = 0;
    for (size_t b = 0; b < choices.size(); ++b) {
      const LevelChoice& now = choices[b][(*pick)[b]];
      for (size_t l = (*pick)[b] + 1; l < choices[b].size(); ++l) {
        const int64_t saved = static_cast<int64_t>(now.bytes.size()) - static_cast<int64_t>(choices[b][l].bytes.size());
        const int64_t more_lost = choices[b][l].lost - now.lost;
        if (saved <= 0) continue;
        if (options.budget_bytes == 0 && lost + more_lost > max_lost) continue;
        const double ratio = static_cast<double>(saved) / static_cast<double>(more_lost + 1);
        if (ratio > best_ratio) {
          best_ratio = ratio;
          best_b = b;
          best_l = l;
        }
      }
    }
    if (best_ratio < 0) {
      if (options.budget_bytes > 0) {
        return Status::invalid_argument("mask budget of " + std::to_string(options.budget_bytes) +
                                        " bytes is below the smallest conservative mask, " + std::to_string(total) +
                                        " bytes");
      }
      return Status::ok();
    }
    total -= static_cast<int64_t>(choices[best_b][(*pick)[best_b]].bytes.size()) -
             static_cast<int64_t>(choices[best_b][best_l].bytes.size());
    lost += choices[best_b][best_l].lost - choices[best_b][(*pick)[best_b]].lost;
    (*pick)[best_b] = best_l;
  }
}

}  // namespace

Result<EncodedMask> encode_coded_mask(const SampledSpace& space, const BlockTiling& tiling,
                                      const MaskOptions& options) {
  const Grid& grid = space.grid;
  const int rank = grid.rank();
  EncodedMask enc;
  enc.scheme = options.scheme;
  enc.tiling = tiling;
  std::vector<std::vector<uint8_t>> voxels(static_cast<size_t>(tiling.block_count()));
  std::vector<MaskBlockSample> mixed;
  for (int64_t b = 0; b < tiling.block_count(); ++b) {
    auto& v = voxels[static_cast<size_t>(b)];
    v.resize(static_cast<size_t>(tiling.block_voxels(b)));
    copy_box_out(grid, tiling.block_box(b), space.forbidden.data(), v.data());
    if (mask_voxels_class(v) == MaskBlockClass::kMixed) mixed.push_back({tiling.block_shape(b), v});
  }
  CSPZ_ASSIGN_OR_RETURN(const MaskContextModel model, MaskContextModel::train(rank, mixed, options.threads));

  std::vector<std::vector<LevelChoice>> choices;
  std::vector<int64_t> choice_block;
  int64_t fixed_bytes = 0;
  enc.blocks.resize(voxels.size());
  for (int64_t b = 0; b < tiling.block_count(); ++b) {
    const auto& v = voxels[static_cast<size_t>(b)];
    const Coord shape = tiling.block_shape(b);
    enc.blocks[static_cast<size_t>(b)] = block_bytes_at(options.scheme, model, shape, v, 0);
    if (options.scheme != MaskScheme::kConservative || mask_voxels_class(v) != MaskBlockClass::kMixed) {
      fixed_bytes += static_cast<int64_t>(enc.blocks[static_cast<size_t>(b)].size());
      continue;
    }
    const int64_t free_in_block = std::count(v.begin(), v.end(), uint8_t{0});
    std::vector<LevelChoice> levels;
    for (int level = 0; level <= coarsest_level(rank, shape); ++level) {
      LevelChoice c;
      c.bytes = block_bytes_at(options.scheme, model, shape, v, level);
      std::vector<uint8_t> back(v.size());
      expand_block(rank, shape, level, coarsen_block(rank, shape, v, level), back);
      c.lost = free_in_block - std::count(back.begin(), back.end(), uint8_t{0});
      levels.push_back(std::move(c));
    }
    choices.push_back(std::move(levels));
    choice_block.push_back(b);
  }
  if (options.scheme == MaskScheme::kConservative) {
    const int64_t free_voxels = std::count(space.forbidden.begin(), space.forbidden.end(), uint8_t{0});
    std::vector<size_t> pick(choices.size(), 0);
    CSPZ_RETURN_IF_ERROR(choose_levels(options, free_voxels, fixed_bytes, choices, &pick));
    for (size_t i = 0; i < choices.size(); ++i)
      enc.blocks[static_cast<size_t>(choice_block[i])] = std::move(choices[i][pick[i]].bytes);
  }
  enc.metadata = nlohmann::json{{"scheme", std::string(mask_scheme_name(options.scheme))},
                                {"codec_version", kCodecVersion},
                                {"rank", rank},
                                {"context", model.to_json()}}
                     .dump();
  return enc;
}

Result<std::unique_ptr<MaskSectionDecoder>> make_coded_mask_decoder(MaskScheme scheme, const nlohmann::json& metadata,
                                                                    const BlockTiling& tiling) {
  JsonFields fields = JsonFields::metadata(metadata, kMaskParamsPath);
  // The lossless scheme's versions 4, 5 and 6 are the tiled layouts (tiled_mask_scheme.h).
  CSPZ_RETURN_IF_ERROR(check_mask_codec_version(fields, mask_scheme_name(scheme), kCodecVersion,
                                                scheme == MaskScheme::kLossless ? "3, 4, 5 and 6" : "3"));
  CSPZ_RETURN_IF_ERROR(check_mask_rank(fields, tiling.rank()));
  CSPZ_ASSIGN_OR_RETURN(const nlohmann::json* context, fields.object("context"));
  CSPZ_ASSIGN_OR_RETURN(MaskContextModel model, MaskContextModel::from_json(*context, tiling.rank()));
  return std::unique_ptr<MaskSectionDecoder>(std::make_unique<CodedMaskDecoder>(scheme, std::move(model), tiling));
}

}  // namespace cspz::detail
