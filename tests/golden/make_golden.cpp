// Writes the golden files into a folder (tests/golden): rank<R>.cspz for each golden rank and
// bad/<name>.cspz for each bad file. Run it only when the format version changes, and add the
// new files beside the old ones.
//   build/tests/golden/cspz_make_golden tests/golden
#include <fstream>
#include <iostream>

#include "golden_spaces.h"

namespace {
bool write(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cspz_make_golden FOLDER\n";
    return 2;
  }
  const std::string dir = argv[1];
  bool ok = true;
  for (const int rank : cspz::golden::kRanks) {
    ok &= write(dir + "/rank" + std::to_string(rank) + ".cspz", cspz::golden::golden_container(rank));
  }
  for (const auto& bad : cspz::golden::bad_files()) ok &= write(dir + "/bad/" + bad.name + ".cspz", bad.bytes);
  if (!ok) std::cerr << "cspz_make_golden: cannot write into " << dir << "\n";
  return ok ? 0 : 1;
}
