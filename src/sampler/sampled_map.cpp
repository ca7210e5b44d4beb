// A robot's space with an analytic mask: sampled block by block straight into the streaming DCT
// compressor, so that the whole space never sits in memory; or, for the tt and auto codecs and
// grids that fit, sampled in memory and compressed whole.
#include <string>

#include "cspz/mask.h"
#include "cspz/sampler.h"

namespace cspz {

namespace {

// Feeds the sampler's blocks to the field compressor and counts forbidden voxels.
class StreamToCompressor final : public BlockConsumer {
 public:
  explicit StreamToCompressor(StreamingFieldCompressor& c) : compressor_(c) {}
  Status consume(int64_t block, const IndexBox&, std::span<const float> field,
                 std::span<const uint8_t> forbidden) override {
    for (const uint8_t f : forbidden) forbidden_voxels += f;
    return compressor_.consume(block, field, forbidden);
  }
  int64_t forbidden_voxels = 0;

 private:
  StreamingFieldCompressor& compressor_;
};

}  // namespace

Result<MapSummary> write_sampled_map(const RobotModel& model, const Grid& grid, const SampleOptions& sampling,
                                     const CompressOptions& field, ContainerWriter& writer,
                                     const std::vector<int64_t>& mask_block_edge) {
  install_robot_models();
  const std::string robot_json = model.to_json();
  // Made first, so that bad mask block edges fail before the sampling.
  CSPZ_ASSIGN_OR_RETURN(const EncodedMask enc, encode_analytic_mask(grid, robot_json, mask_block_edge));
  if (field.codec != FieldCodec::kDct && grid.size() <= kInMemorySamplingVoxels) {
    // tt and auto need the whole field: sampled in memory, then written as a file's space is.
    CSPZ_ASSIGN_OR_RETURN(SampledSpace space, sample_in_memory(model, grid, sampling));
    return write_map(space, field, enc, writer);
  }
  if (field.codec == FieldCodec::kTt) {
    return Status::invalid_argument("CompressOptions::codec: tt needs the whole field in memory, and " +
                                    std::to_string(grid.size()) + " voxels are more than " +
                                    std::to_string(kInMemorySamplingVoxels) + "; use the dct codec");
  }
  FieldSectionSink sink(writer);
  CSPZ_ASSIGN_OR_RETURN(auto compressor, StreamingFieldCompressor::make(grid, field, sink));
  StreamToCompressor consumer(*compressor);
  CSPZ_RETURN_IF_ERROR(sample_space(model, grid, compressor->tiling(), sampling, consumer));
  CSPZ_ASSIGN_OR_RETURN(CompressResult r, compressor->finish());
  return commit_streamed_map(grid, field_info_for(sampling.field), robot_json, std::move(r), enc,
                             consumer.forbidden_voxels, writer);
}

}  // namespace cspz
