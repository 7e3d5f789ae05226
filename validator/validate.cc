// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The validator's entry points: input -> GLB / JSON -> document rules -> report.
#include "validate.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "gltf_input.h"
#include "issue_sink.h"
#include "resources.h"
#include "rules.h"

namespace splinemesh::validator {

const char kValidatorVersion[] = "splinemesh-validator 0.1.0";
const char kExtensionName[] = "EXT_bspline_mesh_compression";

namespace {

// "2026-01-31T12:34:56.789Z".
std::string NowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, int(ms));
  return buf;
}

}  // namespace

ValidationReport ValidateBytes(const uint8_t* data, size_t size, const std::string& uri, const std::string& base_dir,
                               const ValidateOptions& options) {
  ValidationReport report;
  report.uri = uri;
  IssueSink sink(options.max_issues);
  GltfInput input;
  if (data == nullptr) size = 0;
  try {
    if (LooksLikeGlb(data, size, uri)) {
      report.mime_type = "model/gltf-binary";
      ReadGlb(data, size, &sink, &input);
    } else {
      report.mime_type = "model/gltf+json";
      ReadJson(data, size, 0, &sink, &input);
    }
    if (input.has_json && !input.root.is_object()) {
      sink.Add(IssueCode::kTypeMismatch, "", {{"value", ValueForMessage(input.root)}, {"type", "object"}});
    } else if (input.has_json) {
      report.has_info = true;
      Resources resources(input.root, input, base_dir, &sink, options.resource_root);
      CheckDocument(input.root, &resources, &sink, &report.info);
    }
  } catch (const std::exception& e) {  // out of memory; a bug. Report, don't crash.
    sink.Add(IssueCode::kInternalError, "", {{"error", e.what()}});
  }
  report.num_errors = sink.count(Severity::kError);
  report.num_warnings = sink.count(Severity::kWarning);
  report.num_infos = sink.count(Severity::kInformation);
  report.num_hints = sink.count(Severity::kHint);
  report.truncated = sink.truncated();
  report.messages = sink.TakeMessages();
  if (options.write_timestamp) report.validated_at = NowIso8601();
  return report;
}

Result<ValidationReport> ValidateFile(const std::string& path, const ValidateOptions& options) {
  std::ifstream file(path, std::ios::binary);
  std::error_code ec;
  if (!file || std::filesystem::is_directory(path, ec)) return IoError("cannot open '" + path + "'");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) return IoError("cannot read '" + path + "'");
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return ValidateBytes(bytes.data(), bytes.size(), path, base_dir, options);
}

}  // namespace splinemesh::validator
