// The enum/name tables behind the public name functions: every name parses back to its value,
// and an unknown name is an error that lists the choices.
#include "core/name_table.h"

#include <gtest/gtest.h>

#include "cspz/compressor.h"
#include "cspz/fill.h"
#include "cspz/mask.h"
#include "cspz/planner.h"
#include "cspz/robot.h"

namespace cspz {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr detail::NameTable<Colour, 3> kColours{
    {{{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}}}};

TEST(NameTable, NamesAndParsesBothWays) {
  EXPECT_STREQ(kColours.name(Colour::kGreen), "green");
  EXPECT_STREQ(kColours.name(static_cast<Colour>(7)), "?");
  EXPECT_EQ(*kColours.parse("blue", "colour"), Colour::kBlue);
  EXPECT_EQ(kColours.choices(), "red, green or blue");
  const Status bad = kColours.parse("Blue", "colour").status();
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.message(), "unknown colour 'Blue' (choose red, green or blue)");
}

TEST(NameTable, EveryPublicNameParsesBack) {
  for (FillMethod m : {FillMethod::kMean, FillMethod::kNeighbour, FillMethod::kHarmonic, FillMethod::kBiharmonic})
    EXPECT_EQ(*parse_fill_method(fill_method_name(m)), m);
  for (FieldCodec c : {FieldCodec::kDct, FieldCodec::kTt, FieldCodec::kAuto})
    EXPECT_EQ(*parse_field_codec(field_codec_name(c)), c);
  for (QuantizerNorm n : {QuantizerNorm::kL1, QuantizerNorm::kL2, QuantizerNorm::kLInf})
    EXPECT_EQ(*parse_quantizer_norm(quantizer_norm_name(n)), n);
  for (MaskScheme s : {MaskScheme::kLossless, MaskScheme::kConservative, MaskScheme::kHull, MaskScheme::kAnalytic})
    EXPECT_EQ(*mask_scheme_from_name(mask_scheme_name(s)), s);
  for (FieldKind k : {FieldKind::kTau1, FieldKind::kMaxTorque, FieldKind::kEffort})
    EXPECT_EQ(*parse_field_kind(field_kind_name(k)), k);
  for (OmplPlannerKind k : {OmplPlannerKind::kPrmStar, OmplPlannerKind::kLazyPrmStar, OmplPlannerKind::kRrtConnect})
    EXPECT_EQ(*ompl_planner_from_name(ompl_planner_name(k)), k);
  EXPECT_EQ(parse_fill_method("cubic").status().message(),
            "unknown fill method 'cubic' (choose mean, neighbour, harmonic or biharmonic)");
}

}  // namespace
}  // namespace cspz
