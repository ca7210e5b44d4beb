// FieldCodecParams as JSON, and the quantiser norm's names.
#include <nlohmann/json.hpp>

#include "container/json_fields.h"
#include "core/name_table.h"
#include "cspz/compressor.h"

namespace cspz {

namespace {

constexpr detail::NameTable<QuantizerNorm, 3> kNormNames{
    {{{QuantizerNorm::kL1, "1"}, {QuantizerNorm::kL2, "2"}, {QuantizerNorm::kLInf, "inf"}}}};
constexpr detail::NameTable<FieldCodec, 3> kCodecNames{
    {{{FieldCodec::kDct, "dct"}, {FieldCodec::kTt, "tt"}, {FieldCodec::kAuto, "auto"}}}};

}  // namespace

Result<QuantizerNorm> parse_quantizer_norm(const std::string& name) { return kNormNames.parse(name, "quantiser norm"); }

Result<FieldCodec> parse_field_codec(std::string_view name) { return kCodecNames.parse(name, "field codec"); }

const char* field_codec_name(FieldCodec codec) { return kCodecNames.name(codec); }

const char* quantizer_norm_name(QuantizerNorm norm) { return kNormNames.name(norm); }

std::string FieldCodecParams::to_json() const {
  nlohmann::json j;
  j["codec_version"] = codec_version;
  j["slope"] = slope;
  j["norm"] = quantizer_norm_name(norm);
  j["normalisation"] = normalisation;
  return j.dump();
}

Result<FieldCodecParams> FieldCodecParams::from_json(const std::string& json) {
  const auto j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return Status::corruption("dct codec parameters are not a JSON object");
  detail::JsonFields fields = detail::JsonFields::metadata(j, "sections.field.params");
  FieldCodecParams p;
  CSPZ_ASSIGN_OR_RETURN(const int64_t version, fields.int64("codec_version"));
  if (version != kDctCodecVersion) {
    return Status::unsupported("dct codec version " + std::to_string(version) + " (this cspz reads version " +
                               std::to_string(kDctCodecVersion) +
                               (version < kDctCodecVersion ? "; compress the space again" : "") + ")");
  }
  p.codec_version = kDctCodecVersion;
  CSPZ_ASSIGN_OR_RETURN(p.slope, fields.number("slope"));
  if (!(p.slope >= 0.0 && p.slope <= 1e6)) return Status::corruption("dct codec parameters: slope out of range");
  CSPZ_ASSIGN_OR_RETURN(const std::string norm, fields.string("norm"));
  auto n = parse_quantizer_norm(norm);
  if (!n.is_ok()) return Status::corruption("dct codec parameters: " + n.status().message());
  p.norm = *n;
  CSPZ_ASSIGN_OR_RETURN(p.normalisation, fields.number("normalisation"));
  return p;
}

}  // namespace cspz
