// FieldCodecParams as JSON, and the quantiser norm's names.
#include <nlohmann/json.hpp>

#include "cspz/compressor.h"

namespace cspz {

Result<QuantizerNorm> parse_quantizer_norm(const std::string& name) {
  if (name == "1") return QuantizerNorm::kL1;
  if (name == "2") return QuantizerNorm::kL2;
  if (name == "inf") return QuantizerNorm::kLInf;
  return Status::invalid_argument("unknown quantiser norm '" + name + "' (choose 1, 2 or inf)");
}

Result<FieldCodec> parse_field_codec(std::string_view name) {
  if (name == "dct") return FieldCodec::kDct;
  if (name == "tt") return FieldCodec::kTt;
  if (name == "auto") return FieldCodec::kAuto;
  return Status::invalid_argument("unknown field codec '" + std::string(name) + "' (choose dct, tt or auto)");
}

const char* field_codec_name(FieldCodec codec) {
  switch (codec) {
    case FieldCodec::kDct:
      return "dct";
    case FieldCodec::kTt:
      return "tt";
    case FieldCodec::kAuto:
      return "auto";
  }
  return "?";
}

const char* quantizer_norm_name(QuantizerNorm norm) {
  switch (norm) {
    case QuantizerNorm::kL1:
      return "1";
    case QuantizerNorm::kL2:
      return "2";
    case QuantizerNorm::kLInf:
      return "inf";
  }
  return "?";
}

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
  if (j.is_discarded() || !j.is_object()) return Status::corruption("dct codec parameters are not a JSON object");
  FieldCodecParams p;
  const auto v = j.find("codec_version");
  if (v == j.end() || !v->is_number_integer()) return Status::corruption("dct codec parameters: no codec_version");
  p.codec_version = v->get<int>();
  if (p.codec_version != kDctCodecVersion) {
    return Status::unsupported("dct codec version " + std::to_string(p.codec_version) + " (this cspz reads version " +
                               std::to_string(kDctCodecVersion) + ")");
  }
  const auto slope = j.find("slope");
  const auto norm = j.find("norm");
  const auto normalisation = j.find("normalisation");
  if (slope == j.end() || !slope->is_number() || norm == j.end() || !norm->is_string() || normalisation == j.end() ||
      !normalisation->is_number()) {
    return Status::corruption("dct codec parameters need slope, norm and normalisation");
  }
  p.slope = slope->get<double>();
  if (!(p.slope >= 0.0 && p.slope <= 1e6)) return Status::corruption("dct codec parameters: slope out of range");
  auto n = parse_quantizer_norm(norm->get<std::string>());
  if (!n.is_ok()) return Status::corruption("dct codec parameters: " + n.status().message());
  p.norm = *n;
  p.normalisation = normalisation->get<double>();
  return p;
}

}  // namespace cspz
