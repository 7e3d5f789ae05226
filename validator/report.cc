// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Report serialization: Khronos-style JSON (key order as in the Khronos
// validator's validation_result.dart) and a short text summary in the style
// of its command-line tool.
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "validate.h"

namespace splinemesh::validator {

namespace {

using OrderedJson = nlohmann::ordered_json;

double Round3(double v) { return std::round(v * 1000.0) / 1000.0; }

OrderedJson MessageJson(const ValidationMessage& m) {
  OrderedJson j;
  j["code"] = m.code;
  j["message"] = m.message;
  j["severity"] = int(m.severity);
  if (m.pointer) {
    j["pointer"] = *m.pointer;
  } else if (m.offset) {
    j["offset"] = *m.offset;
  }
  return j;
}

OrderedJson PrimitiveJson(const CompressedPrimitiveInfo& p) {
  OrderedJson j;
  j["pointer"] = p.pointer;
  if (p.buffer_view >= 0) j["bufferView"] = p.buffer_view;
  j["streamBytes"] = p.stream_bytes;
  if (!p.stream_version.empty()) j["streamVersion"] = p.stream_version;
  j["decoded"] = p.decoded;
  if (p.inspected) {
    j["mode"] = p.mode;
    j["positionBits"] = p.position_bits;
    j["vertices"] = p.vertices;
    j["faces"] = p.faces;
    j["weldedVertices"] = p.welded_vertices;
    j["components"] = p.components;
    j["bitsPerVertex"] = Round3(p.bits_per_vertex);
    j["bitsPerTriangle"] = Round3(p.bits_per_triangle);
    OrderedJson sections = OrderedJson::object();
    for (const StreamSection& s : p.sections) sections[s.name] = s.bytes;
    j["sections"] = sections;
  }
  j["hasFallback"] = p.has_fallback;
  return j;
}

OrderedJson InfoJson(const AssetInfo& info) {
  OrderedJson j;
  j["version"] = info.version;
  if (!info.min_version.empty()) j["minVersion"] = info.min_version;
  if (!info.generator.empty()) j["generator"] = info.generator;
  if (!info.extensions_used.empty()) j["extensionsUsed"] = info.extensions_used;
  if (!info.extensions_required.empty()) j["extensionsRequired"] = info.extensions_required;
  j["primitivesCount"] = info.primitives_count;
  j["compressedPrimitivesCount"] = info.compressed_primitives.size();
  OrderedJson primitives = OrderedJson::array();
  for (const CompressedPrimitiveInfo& p : info.compressed_primitives) primitives.push_back(PrimitiveJson(p));
  j["compressedPrimitives"] = primitives;
  return j;
}

std::string Location(const ValidationMessage& m) {
  if (m.pointer) return m.pointer->empty() ? "/" : *m.pointer;
  if (m.offset) return "@" + std::to_string(*m.offset);
  return "";
}

}  // namespace

std::string ReportToJson(const ValidationReport& report, int indent) {
  OrderedJson j;
  j["uri"] = report.uri;
  j["mimeType"] = report.mime_type;
  j["validatorVersion"] = report.validator_version;
  if (!report.validated_at.empty()) j["validatedAt"] = report.validated_at;
  OrderedJson issues;
  issues["numErrors"] = report.num_errors;
  issues["numWarnings"] = report.num_warnings;
  issues["numInfos"] = report.num_infos;
  issues["numHints"] = report.num_hints;
  OrderedJson messages = OrderedJson::array();
  for (const ValidationMessage& m : report.messages) messages.push_back(MessageJson(m));
  issues["messages"] = messages;
  issues["truncated"] = report.truncated;
  j["issues"] = issues;
  if (report.has_info || !report.core_info_json.empty() || report.core.state != CoreCheck::State::kNotRequested) {
    OrderedJson info = report.has_info ? InfoJson(report.info) : OrderedJson::object();
    if (report.core.state != CoreCheck::State::kNotRequested) {
      OrderedJson core;
      core["checked"] = report.core.state == CoreCheck::State::kChecked;
      if (report.core.state == CoreCheck::State::kChecked) {
        core["validatorVersion"] = report.core.validator_version;
        core["decodedCopy"] = report.core.decoded_copy;
      } else {
        core["reason"] = report.core.reason;
      }
      info["coreRules"] = core;
    }
    const OrderedJson extra = OrderedJson::parse(report.core_info_json.empty() ? "{}" : report.core_info_json,
                                                 nullptr, false);
    if (extra.is_object()) {
      for (auto it = extra.begin(); it != extra.end(); ++it) {
        if (!info.contains(it.key())) info[it.key()] = it.value();
      }
    }
    j["info"] = info;
  }
  return j.dump(indent, ' ', /*ensure_ascii=*/false, OrderedJson::error_handler_t::replace);
}

std::string ReportToText(const ValidationReport& report) {
  std::string t = report.uri + "\n";
  t += "    Errors: " + std::to_string(report.num_errors) + ", Warnings: " + std::to_string(report.num_warnings) +
       ", Infos: " + std::to_string(report.num_infos) + ", Hints: " + std::to_string(report.num_hints) + "\n";
  for (const ValidationMessage& m : report.messages) {
    t += std::string("    ") + SeverityName(m.severity) + ": " + m.code + ": " + Location(m) + ": " + m.message + "\n";
  }
  if (report.truncated) t += "    (more issues not listed)\n";
  switch (report.core.state) {
    case CoreCheck::State::kNotRequested: break;
    case CoreCheck::State::kChecked:
      t += "    Core glTF 2.0 rules: checked by the Khronos glTF-Validator " + report.core.validator_version +
           (report.core.decoded_copy ? " on the decoded copy" : "") + "\n";
      break;
    case CoreCheck::State::kNotChecked:
      t += "    Core glTF 2.0 rules: NOT checked (" + report.core.reason + ")\n";
      break;
  }
  for (const CompressedPrimitiveInfo& p : report.info.compressed_primitives) {
    t += "    " + p.pointer + ": ";
    if (!p.inspected) {
      t += "stream not readable\n";
      continue;
    }
    char bpv[32];
    std::snprintf(bpv, sizeof(bpv), "%.2f", p.bits_per_vertex);
    t += std::to_string(p.vertices) + " vertices, " + std::to_string(p.faces) + " faces, " +
         std::to_string(p.stream_bytes) + " bytes (" + bpv + " bits/vertex)" + (p.decoded ? "" : ", does not decode") +
         "\n";
  }
  return t;
}

bool HasErrors(const ValidationReport& report) { return report.num_errors > 0; }

}  // namespace splinemesh::validator
