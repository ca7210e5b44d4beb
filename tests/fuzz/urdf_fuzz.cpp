// Fuzz target: the URDF and SRDF files a user passes to `cspz sample --urdf FILE --base LINK
// --tip LINK --srdf FILE`. The input is the base link's name on the first line, the tip's on the
// second, then the URDF text, and optionally a line "SRDF" followed by the SRDF text. A chain
// that builds must survive its model's JSON round trip and evaluate one configuration; an SRDF
// that reads splits its pairs into kept and ignored ones, and a chain that builds builds with
// the kept ones as its allowed pairs.
#include <algorithm>
#include <string>
#include <string_view>

#include "cspz/robot.h"
#include "cspz/srdf.h"
#include "fuzz_check.h"
#include "robot_check.h"

namespace {

// The next line of `text` from `*at` (without its newline), moving *at past it.
std::string_view next_line(std::string_view text, size_t* at) {
  const size_t end = std::min(text.find('\n', *at), text.size());
  const std::string_view line = text.substr(*at, end - *at);
  *at = std::min(end + 1, text.size());
  return line;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  size_t at = 0;
  cspz::UrdfRobotSpec spec;
  spec.base_link = std::string(next_line(input, &at));
  spec.tip_link = std::string(next_line(input, &at));
  const std::string_view rest = input.substr(at);
  const size_t split = rest.find("\nSRDF\n");
  spec.urdf_text = std::string(rest.substr(0, split));
  const auto model = cspz::make_urdf_robot(spec);
  if (model) cspz::fuzz::check_model(**model);
  if (split == std::string_view::npos) return 0;
  const auto pairs = cspz::read_srdf_pairs(spec, rest.substr(split + 6));
  if (!pairs || !model) return 0;
  // The kept pairs name links of the chain, so the chain builds with them as allowed pairs.
  for (const cspz::SrdfDisabledPair& p : pairs->kept) spec.allowed_pairs.emplace_back(p.link1, p.link2);
  CSPZ_FUZZ_CHECK(cspz::make_urdf_robot(spec).is_ok());
  return 0;
}
