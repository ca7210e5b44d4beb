// A robot package's SRDF: the link pairs it says never need a collision check
// (<disable_collisions link1="..." link2="..." reason="Adjacent|Never|Default|..."/>), split
// against a URDF chain: the pairs whose links are both on the chain become the robot's allowed
// pairs (UrdfRobotSpec::allowed_pairs); the others are ignored, each with the reason.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "cspz/robot.h"
#include "cspz/status.h"

namespace cspz {

struct SrdfDisabledPair {
  std::string link1, link2;
  std::string reason;  // the SRDF's reason attribute, empty when absent
};

struct SrdfIgnoredPair {
  SrdfDisabledPair pair;
  std::string why;  // e.g. "link 'hand' is not on the chain from 'base' to 'tip'"
};

struct SrdfPairs {
  std::vector<SrdfDisabledPair> kept;  // both links on the chain, in the SRDF's order
  std::vector<SrdfIgnoredPair> ignored;
};

// Reads the disable_collisions elements of `srdf_text` and splits them against the chain of
// `spec` (its urdf_text, base_link and tip_link; the rest of spec is not used). Errors (invalid
// argument, not found): the text is not XML, its root is not <robot>, an element lacks link1 or
// link2, an element names a link the URDF lacks; and the URDF's own errors.
Result<SrdfPairs> read_srdf_pairs(const UrdfRobotSpec& spec, std::string_view srdf_text);

}  // namespace cspz
