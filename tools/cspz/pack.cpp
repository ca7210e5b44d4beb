// cspz pack RAW.h5|X.npy -o FILE.cspz [--block B|B1,...] [--mask-block B|B1,...]: stores a raw
// space in a container with the raw codecs (uncompressed). HDF5 input streams block by block.
#include <iostream>

#include "command.h"
#include "cspz/container.h"
#include "cspz/raw_io.h"
#include "cspz/raw_pack.h"

namespace cspz::tool {
namespace {

constexpr int64_t kDefaultEdge = 8;

struct PackOptions {
  std::string input;
  std::string output;
  std::vector<int64_t> block;
  std::vector<int64_t> mask_block;
};

// One edge per axis from 1 or rank values; an edge larger than its axis shrinks to the axis.
Result<std::vector<int64_t>> edges_for(const Grid& grid, const std::vector<int64_t>& given, const char* flag) {
  std::vector<int64_t> v = given.empty() ? std::vector<int64_t>{kDefaultEdge} : given;
  if (v.size() != 1 && v.size() != static_cast<size_t>(grid.rank())) {
    return Status::invalid_argument(std::string(flag) + " needs 1 or " + std::to_string(grid.rank()) + " values, got " +
                                    std::to_string(v.size()));
  }
  std::vector<int64_t> out;
  for (int a = 0; a < grid.rank(); ++a) {
    const int64_t e = v.size() == 1 ? v[0] : v[static_cast<size_t>(a)];
    if (e < 1) return Status::invalid_argument(std::string(flag) + " values must be at least 1");
    out.push_back(std::min(e, grid.shape()[a]));
  }
  return out;
}

Status pack(const PackOptions& o) {
  SampledSpace in_memory;
  std::unique_ptr<RawReader> reader;
  RawPackInput input;
  BoxSource source;
  if (is_npy_path(o.input)) {
    CSPZ_ASSIGN_OR_RETURN(in_memory, read_npy(o.input));
    input.grid = in_memory.grid;
    input.info = in_memory.info;
    input.robot_json = in_memory.robot_json;
    source = box_source_of(in_memory);
  } else {
    CSPZ_ASSIGN_OR_RETURN(reader, RawReader::open(o.input));
    input.grid = reader->grid();
    input.info = reader->info();
    input.robot_json = reader->robot_json();
    source = [&reader](const IndexBox& box, std::span<float> f, std::span<uint8_t> m) {
      return reader->read_box(box, f, m);
    };
  }
  CSPZ_ASSIGN_OR_RETURN(input.field_edge, edges_for(input.grid, o.block, "--block"));
  CSPZ_ASSIGN_OR_RETURN(input.mask_edge,
                        edges_for(input.grid, o.mask_block.empty() ? o.block : o.mask_block, "--mask-block"));
  if (stderr_is_terminal()) {  // progress: the voxels read so far (twice over when the tilings differ)
    const int64_t total = input.grid.size() * (input.field_edge == input.mask_edge ? 1 : 2);
    source = [inner = std::move(source), total, done = int64_t{0}, shown = int64_t{-1}, rank = input.grid.rank()](
                 const IndexBox& box, std::span<float> f, std::span<uint8_t> m) mutable {
      done += box.voxels(rank);
      if (100 * done / total != shown) {
        shown = 100 * done / total;
        std::cerr << "\rcspz pack: " << shown << "%" << (done == total ? "\n" : "") << std::flush;
      }
      return inner(box, f, m);
    };
  }
  CSPZ_ASSIGN_OR_RETURN(auto writer, ContainerWriter::create(o.output));
  return pack_raw(input, source, *writer);
}

CommandRegistration reg{
    "pack", 25, [](CLI::App& root, int& exit_code) {
      auto opts = std::make_shared<PackOptions>();
      auto* cmd =
          root.add_subcommand("pack", "Store a raw space (HDF5 or .npy) in a .cspz file, uncompressed (raw codecs)");
      cmd->add_option("input", opts->input, "RAW.h5 (doc/design.md's layout) or X.npy (+ X.mask.npy, X.meta.json)")
          ->required();
      cmd->add_option("-o,--output", opts->output, "The .cspz file to write")->required();
      cmd->add_option("--block", opts->block,
                      "Block edge, one for all axes or one per axis (default 8, at most the axis)")
          ->delimiter(',');
      cmd->add_option("--mask-block", opts->mask_block, "The mask's block edge (default: as --block)")->delimiter(',');
      cmd->callback([opts, &exit_code] { exit_code = finish("pack", pack(*opts)); });
    }};

}  // namespace
}  // namespace cspz::tool
