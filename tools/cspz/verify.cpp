// cspz verify FILE: checks every checksum and decodes every block; exit 0 when sound, 1 when
// not (naming the first bad section or block), 2 when the file cannot be read at all.
#include <algorithm>
#include <iostream>

#include "command.h"
#include "container_input.h"
#include "cspz/codec.h"
#include "cspz/container.h"

namespace cspz::tool {
namespace {

// Decodes every block of both sections with the registered codecs.
Status decode_all_blocks(const ContainerReader& r) {
  CSPZ_ASSIGN_OR_RETURN(auto field, make_field_decoder(r));
  CSPZ_ASSIGN_OR_RETURN(auto mask, make_mask_decoder(r));
  std::vector<float> f(static_cast<size_t>(r.tiling(Section::kField).max_block_voxels()));
  std::vector<uint8_t> m(static_cast<size_t>(r.tiling(Section::kMask).max_block_voxels()));
  std::vector<uint8_t> scratch(
      static_cast<size_t>(std::max(r.max_block_bytes(Section::kField), r.max_block_bytes(Section::kMask))));
  std::span<const uint8_t> bytes;
  for (int64_t b = 0; b < r.tiling(Section::kField).block_count(); ++b) {
    CSPZ_RETURN_IF_ERROR(r.read_block(Section::kField, b, scratch.data(), &bytes));
    const auto n = static_cast<size_t>(r.tiling(Section::kField).block_voxels(b));
    CSPZ_RETURN_IF_ERROR(field->decode_block(b, bytes, std::span<float>(f.data(), n)));
  }
  for (int64_t b = 0; b < r.tiling(Section::kMask).block_count(); ++b) {
    CSPZ_RETURN_IF_ERROR(r.read_block(Section::kMask, b, scratch.data(), &bytes));
    const auto n = static_cast<size_t>(r.tiling(Section::kMask).block_voxels(b));
    CSPZ_RETURN_IF_ERROR(mask->decode_block(b, bytes, std::span<uint8_t>(m.data(), n)));
  }
  return Status::ok();
}

int run_verify(const std::string& path) {
  auto r = ContainerReader::open(path);
  if (!r.is_ok()) {
    const Status st = explain_not_a_container(path, r.status());
    print_error("verify", st.to_string());
    const StatusCode c = st.code();
    return c == StatusCode::kCorruption || c == StatusCode::kUnsupported ? 1 : exit_code_for(st);
  }
  Status st = r.value()->verify();
  if (st.is_ok()) {
    st = decode_all_blocks(*r.value());
    if (!st.is_ok()) st = st.with_context(path);
  }
  if (!st.is_ok()) {
    print_error("verify", st.to_string());
    return 1;
  }
  const auto& m = r.value()->metadata();
  std::cout << path << ": ok (" << m.grid.size() << " voxels; field " << m.section(Section::kField).codec << ", mask "
            << m.section(Section::kMask).codec << "; every checksum and block sound)\n";
  return 0;
}

CommandRegistration reg{"verify", 50, [](CLI::App& root, int& exit_code) {
                          auto path = std::make_shared<std::string>();
                          auto* cmd = root.add_subcommand("verify",
                                                          "Check every checksum and decode every block of a .cspz file "
                                                          "(exit 0 when sound, 1 when not)");
                          cmd->add_option("file", *path, "The .cspz file")->required();
                          cmd->callback([path, &exit_code] { exit_code = run_verify(*path); });
                        }};

}  // namespace
}  // namespace cspz::tool
