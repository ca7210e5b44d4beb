#include "mask/analytic_mask_scheme.h"

#include <string>
#include <vector>

#include "cspz/robot.h"

namespace cspz::detail {

namespace {

constexpr int kCodecVersion = 1;

Result<std::unique_ptr<RobotModel>> robot_for(const Grid& grid, std::string_view robot_json) {
  if (robot_json.empty()) return Status::invalid_argument("the analytic mask needs the robot model, and the space has none");
  const nlohmann::json j = nlohmann::json::parse(robot_json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Status::corruption("the robot description is not JSON");
  CSPZ_ASSIGN_OR_RETURN(auto robot, robot_from_json(j));
  if (robot->dof() != grid.rank()) {
    return Status::invalid_argument("the robot has " + std::to_string(robot->dof()) + " joints but the grid " +
                                    std::to_string(grid.rank()) + " axes");
  }
  return robot;
}

class AnalyticMaskDecoder final : public MaskSectionDecoder {
 public:
  AnalyticMaskDecoder(std::unique_ptr<RobotModel> robot, Grid grid, BlockTiling tiling)
      : robot_(std::move(robot)), grid_(std::move(grid)), tiling_(std::move(tiling)) {}

  MaskScheme scheme() const override { return MaskScheme::kAnalytic; }

  Result<MaskBlockClass> block_class(int64_t block, std::span<const uint8_t>) const override {
    if (block < 0 || block >= tiling_.block_count()) return Status::invalid_argument("mask block " + std::to_string(block) + " does not exist");
    return MaskBlockClass::kMixed;
  }

  Status decode_block(int64_t block, std::span<const uint8_t>, std::span<uint8_t> out) const override {
    if (block < 0 || block >= tiling_.block_count()) return Status::invalid_argument("mask block " + std::to_string(block) + " does not exist");
    const IndexBox box = tiling_.block_box(block);
    const auto n = static_cast<size_t>(box.voxels(grid_.rank()));
    if (out.size() < n) return Status::invalid_argument("mask block output holds fewer voxels than the block");
    std::vector<float> field(n);
    // The weight kind does not change the collision check; tau1 is the cheapest.
    auto evaluator = robot_->make_evaluator(FieldKind::kTau1);
    return evaluator->evaluate_box(grid_, box, field, out.first(n)).with_context("analytic mask block " + std::to_string(block));
  }

 private:
  std::unique_ptr<RobotModel> robot_;
  Grid grid_;
  BlockTiling tiling_;
};

}  // namespace

Result<EncodedMask> encode_analytic_mask(const Grid& grid, std::string_view robot_json, const BlockTiling& tiling) {
  CSPZ_RETURN_IF_ERROR(robot_for(grid, robot_json).status());
  EncodedMask enc;
  enc.scheme = MaskScheme::kAnalytic;
  enc.tiling = tiling;
  enc.metadata = {{"scheme", "analytic"}, {"codec_version", kCodecVersion}};
  return enc;
}

Result<std::unique_ptr<MaskSectionDecoder>> make_analytic_mask_decoder(const nlohmann::json& metadata, const BlockTiling& tiling,
                                                                       const Grid& grid, std::string_view robot_json) {
  if (!metadata.contains("codec_version") || metadata["codec_version"] != kCodecVersion) {
    return Status::unsupported("analytic mask codec version " + (metadata.contains("codec_version") ? metadata["codec_version"].dump() : std::string("(none)")) +
                               " is not supported (this build reads 1)");
  }
  if (grid.shape() != tiling.grid_shape()) return Status::corruption("analytic mask tiling does not tile the file's grid");
  CSPZ_ASSIGN_OR_RETURN(auto robot, robot_for(grid, robot_json));
  return std::unique_ptr<MaskSectionDecoder>(std::make_unique<AnalyticMaskDecoder>(std::move(robot), grid, tiling));
}

}  // namespace cspz::detail
