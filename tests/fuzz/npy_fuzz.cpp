// Fuzz target: the .npy parser (numpy's format, as cspz reads raw spaces), from memory. An array
// that parses must have the data its header promises, inside the input.
#include <cstdint>
#include <span>

#include "cspz/file.h"
#include "fuzz_check.h"
#include "rawio/npy_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = cspz::MemoryFile::borrowing(std::span(data, size));
  const auto array = cspz::detail::parse_npy(*file);
  if (!array) return 0;
  CSPZ_FUZZ_CHECK(!array->shape.empty() && array->shape.size() <= 8);
  CSPZ_FUZZ_CHECK(array->data.data() >= data && array->data.data() + array->data.size() <= data + size);
  return 0;
}
