// Writes the golden files into a folder (tests/golden): rank<R>.cspz for each golden rank,
// bad/<name>.cspz for each bad file, codecs/<name>.cspz for each codec version and
// codecs/decoded.json with their decoded checksums. Run it only when the format version or a
// codec version changes, and keep the old codec files beside the new ones (git checkout them
// back: a reader must go on reading them, or refuse them with advice).
//   build/tests/golden/cspz_make_golden tests/golden
#include <fstream>
#include <iostream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "cspz/box_decoder.h"
#include "cspz/container.h"
#include "golden_spaces.h"

namespace {
bool write(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}
std::vector<uint8_t> read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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
  nlohmann::json decoded = nlohmann::json::object();
  for (const auto& g : cspz::golden::coded_goldens()) {
    // An older version this build only reads keeps its committed file.
    const std::vector<uint8_t> bytes = g.written ? g.bytes : read(dir + "/codecs/" + g.name + ".cspz");
    if (bytes.empty()) {
      std::cerr << "cspz_make_golden: this build cannot write " << g.name << (g.written ? "" : ", nor read it") << "\n";
      ok = false;
      continue;
    }
    if (g.written) ok &= write(dir + "/codecs/" + g.name + ".cspz", bytes);
    auto reader = cspz::ContainerReader::open(cspz::MemoryFile::borrowing(bytes));
    const auto space = reader ? cspz::decode_space(**reader) : cspz::Result<cspz::SampledSpace>(reader.status());
    if (!space) {
      std::cerr << "cspz_make_golden: " << g.name << ": " << space.status().to_string() << "\n";
      return 1;
    }
    decoded[g.name] = {{"field", cspz::golden::field_checksum(*space)}, {"mask", cspz::golden::mask_checksum(*space)}};
  }
  const std::string text = decoded.dump(1) + "\n";
  ok &= write(dir + "/codecs/decoded.json", std::vector<uint8_t>(text.begin(), text.end()));
  if (!ok) std::cerr << "cspz_make_golden: cannot write into " << dir << "\n";
  return ok ? 0 : 1;
}
