#include "container_input.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace cspz::tool {
namespace {

// HDF5's signature sits at byte 0 or, after a user block, at 512, 1024, 2048, ... (the HDF5
// file format specification, "Format Signature").
constexpr std::array<char, 8> kHdf5Signature = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
constexpr std::array<char, 6> kNpyMagic = {'\x93', 'N', 'U', 'M', 'P', 'Y'};

template <size_t N>
bool has_bytes_at(std::ifstream& in, std::uintmax_t offset, const std::array<char, N>& bytes) {
  std::array<char, N> got{};
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  return in.read(got.data(), N) && got == bytes;
}

bool is_hdf5(std::ifstream& in, std::uintmax_t size) {
  for (std::uintmax_t at = 0; at + kHdf5Signature.size() <= size; at = at == 0 ? 512 : 2 * at) {
    if (has_bytes_at(in, at, kHdf5Signature)) return true;
  }
  return false;
}

}  // namespace

Status explain_not_a_container(const std::string& path, const Status& open_error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::invalid_argument(path + " is a directory, not a cspz container file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return open_error;
  if (size == 0) return Status::corruption(path + " is an empty file (0 bytes), not a cspz container");
  std::ifstream in(path, std::ios::binary);
  if (!in) return open_error;
  const std::string make_one = "make one with `cspz compress " + path + " -o OUT.cspz` (or `cspz pack " + path +
                               " -o OUT.cspz` to store it uncompressed)";
  if (is_hdf5(in, size)) {
    return Status::invalid_argument(
        path + " is an HDF5 file, not a cspz container; if it holds a raw space (doc/design.md's " +
        "layout: /field, /forbidden), " + make_one);
  }
  if (has_bytes_at(in, 0, kNpyMagic))
    return Status::invalid_argument(path + " is a .npy array, not a cspz container; " + make_one);
  return open_error;
}

}  // namespace cspz::tool
