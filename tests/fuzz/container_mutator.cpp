// The container target's mutator (libFuzzer builds only): a mutation of libFuzzer's own, then
// every checksum resealed as doc/format.md describes, so that a mutated file gets past the
// checksums to the checks and decoders behind them. Three times in four it mutates one part of
// a file it can take apart (the metadata or one block, which may change size) and joins the
// parts again; otherwise the whole file's bytes (the header, index and footer included).
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "container/container_patch.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

// `part` mutated by libFuzzer, growing by at most `room` bytes.
void mutate(std::vector<uint8_t>& part, size_t room) {
  const size_t size = part.size();
  if (size + room == 0) return;
  part.resize(size + room);
  part.resize(LLVMFuzzerMutate(part.data(), size, part.size()));
}

std::vector<uint8_t> mutate_part(cspz::testing::ContainerParts parts, size_t room, std::minstd_rand& rng) {
  const size_t blocks = parts.blocks[0].size() + parts.blocks[1].size();
  const size_t pick = rng() % (blocks + 1);
  if (pick == blocks) {
    std::vector<uint8_t> text(parts.metadata.begin(), parts.metadata.end());
    mutate(text, room);
    parts.metadata.assign(text.begin(), text.end());
  } else {
    const size_t s = pick < parts.blocks[0].size() ? 0 : 1;
    mutate(parts.blocks[s][s == 0 ? pick : pick - parts.blocks[0].size()], room);
  }
  return cspz::testing::join(parts);
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  const std::vector<uint8_t> input(data, data + size);
  const auto parts = cspz::testing::split(input);
  if (parts && rng() % 4 != 0) {
    const std::vector<uint8_t> joined = mutate_part(*parts, max_size > size ? max_size - size : 0, rng);
    if (joined.size() <= max_size) {
      std::memcpy(data, joined.data(), joined.size());
      return joined.size();
    }
  }
  std::vector<uint8_t> bytes(data, data + LLVMFuzzerMutate(data, size, max_size));
  cspz::testing::reseal_all(bytes);
  std::memcpy(data, bytes.data(), bytes.size());
  return bytes.size();
}
