// Fuzz target: the raw HDF5 reader (doc/design.md's layout), on the input written to a
// temporary file (HDF5 reads files only): open, then a read of the box of at most 2 voxels per
// axis at the grid's origin. libhdf5 runs in the reader's child process, whose coverage the
// fuzzer does not see: this covers the reader's side (the child's replies, its failures and the
// checks of what it read), and that no file the child fails on harms the caller. A step of
// more than half a second is a hang (RawReadOptions::step_seconds).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cspz/raw_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = std::string(P_tmpdir) + "/cspz_fuzz_hdf5_" + std::to_string(getpid()) + ".h5";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  const bool written = std::fwrite(data, 1, size, f) == size;
  std::fclose(f);
  if (written) {
    if (auto reader = cspz::RawReader::open(path, {.step_seconds = 0.5})) {
      const cspz::Grid& grid = (*reader)->grid();
      cspz::IndexBox box;
      for (int a = 0; a < grid.rank(); ++a) box.hi[a] = std::min<int64_t>(grid.shape()[a], 2);
      const auto n = static_cast<size_t>(box.voxels(grid.rank()));
      std::vector<float> field(n);
      std::vector<uint8_t> forbidden(n);
      (void)(*reader)->read_box(box, field, forbidden);
    }
  }
  std::remove(path.c_str());
  return 0;
}
