// The library names its options in messages; the tool's user knows them as flags.
#include <string>
#include <utility>

#include "command.h"

namespace cspz::tool {

namespace {

// Longer names first, so that no name is replaced inside a longer one.
constexpr std::pair<const char*, const char*> kOptionFlags[] = {
    {"CompressOptions::rate: the threshold mode", "--threshold"},
    {"CompressOptions::rate: target bytes", "--target-bytes"},
    {"CompressOptions::rate: the value", "the rate value (--max-error, --max-abs-error, --rmse, --threshold)"},
    {"CompressOptions::block_edge", "--block"},
    {"CompressOptions::codec", "--field-codec"},
    {"CompressOptions::dead_zone", "--dead-zone"},
    {"CompressOptions::slope", "--slope"},
    {"CompressOptions::threads", "--threads"},
    {"MaskOptions::block_edge", "--mask-block"},
    {"MaskOptions::budget_bytes", "--mask-budget"},
    {"MaskOptions::tile_edge", "--mask-tile"},
    {"MaskOptions::max_free_loss", "--mask-tolerance"},
    {"ReaderOptions::cache_bytes", "--cache-bytes"},
    {"UrdfMeshOptions::package_path", "--package-path DIR"},
    {"UrdfFiles::srdf", "--srdf"},
};

}  // namespace

std::string flags_for_options(std::string message) {
  for (const auto& [option, flag] : kOptionFlags) {
    const std::string name(option);
    for (size_t at = message.find(name); at != std::string::npos; at = message.find(name, at)) {
      message.replace(at, name.size(), flag);
      at += std::string(flag).size();
    }
  }
  return message;
}

}  // namespace cspz::tool
