#include "mask/analytic_mask_scheme.h"

#include <string>

#include "cspz/forbidden_oracle.h"

namespace cspz::detail {

namespace {

constexpr int kCodecVersion = 1;

Result<std::unique_ptr<ForbiddenOracle>> oracle_for(const Grid& grid, std::string_view robot_json) {
  if (robot_json.empty())
    return Status::invalid_argument("the analytic mask needs the robot model, and the space has none");
  const ForbiddenOracleFactory factory = forbidden_oracle_factory();
  if (factory == nullptr) {
    return Status::unsupported(
        "the analytic mask reruns the robot model, and this program has no robot models "
        "(cspz_robotics' install_robot_models())");
  }
  return factory(grid, robot_json);
}

class AnalyticMaskDecoder final : public MaskSectionDecoder {
 public:
  AnalyticMaskDecoder(std::unique_ptr<ForbiddenOracle> oracle, int rank, BlockTiling tiling)
      : oracle_(std::move(oracle)), rank_(rank), tiling_(std::move(tiling)) {}

  MaskScheme scheme() const override { return MaskScheme::kAnalytic; }
  const ForbiddenOracle* voxel_oracle() const override { return oracle_.get(); }

  Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t>) const override {
    if (block < 0 || block >= tiling_.block_count())
      return Status::invalid_argument("mask block " + std::to_string(block) + " does not exist");
    return MaskBlockClass::kMixed;
  }

  Status decode_block(int64_t block, std::span<const uint8_t>, std::span<uint8_t> out) const override {
    if (block < 0 || block >= tiling_.block_count())
      return Status::invalid_argument("mask block " + std::to_string(block) + " does not exist");
    const IndexBox box = tiling_.block_box(block);
    const auto n = static_cast<size_t>(box.voxels(rank_));
    if (out.size() < n) return Status::invalid_argument("mask block output holds fewer voxels than the block");
    return oracle_->forbidden_box(box, out.first(n)).with_context("analytic mask block " + std::to_string(block));
  }

 private:
  std::unique_ptr<ForbiddenOracle> oracle_;
  int rank_;
  BlockTiling tiling_;
};

}  // namespace

Result<EncodedMask> encode_analytic_mask(const Grid& grid, std::string_view robot_json, const BlockTiling& tiling) {
  CSPZ_RETURN_IF_ERROR(oracle_for(grid, robot_json).status());
  EncodedMask enc;
  enc.scheme = MaskScheme::kAnalytic;
  enc.tiling = tiling;
  enc.metadata = nlohmann::json{{"scheme", "analytic"}, {"codec_version", kCodecVersion}}.dump();
  return enc;
}

Result<std::unique_ptr<MaskSectionDecoder>> make_analytic_mask_decoder(const nlohmann::json& metadata,
                                                                       const BlockTiling& tiling, const Grid& grid,
                                                                       std::string_view robot_json) {
  JsonFields fields = JsonFields::metadata(metadata, kMaskParamsPath);
  CSPZ_RETURN_IF_ERROR(check_mask_codec_version(fields, "analytic", kCodecVersion, "1"));
  if (grid.shape() != tiling.grid_shape())
    return Status::corruption("analytic mask tiling does not tile the file's grid");
  CSPZ_ASSIGN_OR_RETURN(auto oracle, oracle_for(grid, robot_json));
  return std::unique_ptr<MaskSectionDecoder>(
      std::make_unique<AnalyticMaskDecoder>(std::move(oracle), grid.rank(), tiling));
}

}  // namespace cspz::detail
