// cspz decompress FILE.cspz -o OUT.h5|OUT.npy: decodes a container through the codec registry
// (any codec it knows) into the raw HDF5 layout (streamed block by block) or .npy.
#include <iostream>

#include "command.h"
#include "cspz/box_decoder.h"
#include "cspz/container.h"
#include "cspz/raw_io.h"

namespace cspz::tool {
namespace {

struct DecompressOptions {
  std::string input;
  std::string output;
};

Status decompress_to_hdf5(const ContainerReader& r, const std::string& output) {
  const ContainerMetadata& m = r.metadata();
  CSPZ_ASSIGN_OR_RETURN(auto decoder, BoxDecoder::make(r));
  CSPZ_ASSIGN_OR_RETURN(auto writer, RawWriter::create(output, m.grid, m.info, m.robot_json));
  const BlockTiling& tiling = r.tiling(Section::kField);
  std::vector<float> field;
  std::vector<uint8_t> forbidden;
  const bool show_progress = stderr_is_terminal();
  for (int64_t b = 0; b < tiling.block_count(); ++b) {
    const IndexBox box = tiling.block_box(b);
    const auto n = static_cast<size_t>(box.voxels(m.grid.rank()));
    field.resize(n);
    forbidden.resize(n);
    CSPZ_RETURN_IF_ERROR(decoder->decode_box(box, field, forbidden));
    CSPZ_RETURN_IF_ERROR(writer->write_box(box, field, forbidden));
    const int64_t percent = 100 * (b + 1) / tiling.block_count();
    if (show_progress && percent != 100 * b / tiling.block_count()) {
      std::cerr << "\rcspz decompress: " << percent << "%" << (b + 1 == tiling.block_count() ? "\n" : "") << std::flush;
    }
  }
  return writer->commit();
}

Status decompress(const DecompressOptions& o) {
  CSPZ_ASSIGN_OR_RETURN(auto reader, ContainerReader::open(o.input));
  if (!is_npy_path(o.output)) return decompress_to_hdf5(*reader, o.output);
  CSPZ_ASSIGN_OR_RETURN(const SampledSpace space, decode_space(*reader));
  return write_npy(o.output, space);
}

CommandRegistration reg{"decompress", 30, [](CLI::App& root, int& exit_code) {
                          auto opts = std::make_shared<DecompressOptions>();
                          auto* cmd =
                              root.add_subcommand("decompress", "Decode a .cspz file into the raw HDF5 layout or .npy");
                          cmd->add_option("input", opts->input, "The .cspz file")->required();
                          cmd->add_option("-o,--output", opts->output,
                                          "OUT.h5 (doc/design.md's layout) or OUT.npy (+ OUT.mask.npy, OUT.meta.json)")
                              ->required();
                          cmd->callback([opts, &exit_code] { exit_code = finish("decompress", decompress(*opts)); });
                        }};

}  // namespace
}  // namespace cspz::tool
