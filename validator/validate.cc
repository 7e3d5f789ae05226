// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The validator's entry points: input -> GLB / JSON -> document rules -> report.
#include "validate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "decoded_copy.h"
#include "gltf_input.h"
#include "issue_sink.h"
#include "khronos.h"
#include "resource_paths.h"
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

std::string LocationKey(const ValidationMessage& m) {
  return m.code + (m.pointer ? " " + *m.pointer : "") + (m.offset ? " @" + std::to_string(*m.offset) : "");
}

// `pointer` of the copy as a pointer of the original (decoded_copy.h).
std::string MapPointer(const std::string& pointer, const DecodedCopy& copy) {
  for (const auto& [in_copy, original] : copy.pointer_map) {
    if (pointer == in_copy || pointer.compare(0, in_copy.size() + 1, in_copy + "/") == 0) return original;
  }
  return pointer;
}

// True for a message that only checking the copy (or the original without
// knowing the extension) produces.
bool CopyArtefact(const ValidationMessage& m, const DecodedCopy& copy) {
  if (m.offset && copy.rewritten) return true;  // offsets into the copy; the original's are checked here
  if (m.code == "UNSUPPORTED_EXTENSION" && m.message.find(kExtensionName) != std::string::npos) return true;
  if (m.code == "UNUSED_OBJECT" && m.pointer) {
    for (uint64_t view : copy.stream_views) {
      if (*m.pointer == "/bufferViews/" + std::to_string(view)) return true;
    }
  }
  return false;
}

// Runs the Khronos validator on the decoded copy (or the original bytes) and
// appends its messages, mapped and without the copy's artefacts.
void CheckCoreRules(const uint8_t* data, size_t size, const std::string& uri, const std::string& base_dir,
                    const ValidateOptions& options, const GltfInput& input, const DecodedCopy& copy,
                    std::vector<ValidationMessage>* messages, ValidationReport* report) {
  KhronosRun run;
  run.node = options.node;
  run.validator_dir = options.khronos_validator;
  run.file_name = LooksLikeGlb(data, size, uri) ? "asset.glb" : "asset.gltf";
  if (copy.rewritten) {
    run.data = copy.file.data();
    run.size = copy.file.size();
    if (!copy.buffer.empty()) run.extra_files[copy.buffer_uri] = &copy.buffer;
  } else {
    run.data = data;
    run.size = size;
  }
  if (input.has_json) {
    for (const std::string& u : ExternalUris(input.root)) {
      std::string path;
      const Status s = ResolveResourceUri(u, base_dir, options.resource_root, &path);
      run.resources[u] = s.ok() ? KhronosResource{path, ""} : KhronosResource{"", s.message()};
    }
  }
  Json khronos;
  std::string why;
  if (!RunKhronosValidator(run, &khronos, &why)) {
    report->core.state = CoreCheck::State::kNotChecked;
    report->core.reason = why;
    ValidationMessage m;
    m.code = GetIssueType(IssueCode::kCoreRulesNotChecked).code;
    m.severity = GetIssueType(IssueCode::kCoreRulesNotChecked).severity;
    m.message = FormatIssueMessage(IssueCode::kCoreRulesNotChecked, {{"reason", why}});
    m.pointer = "";
    messages->push_back(std::move(m));
    return;
  }
  report->core.state = CoreCheck::State::kChecked;
  report->core.decoded_copy = copy.rewritten;
  if (khronos.contains("validatorVersion") && khronos["validatorVersion"].is_string()) {
    report->core.validator_version = khronos["validatorVersion"].get<std::string>();
  }
  std::set<std::string> seen;
  for (const ValidationMessage& m : *messages) seen.insert(LocationKey(m));
  const Json* issues = Member(khronos, "issues");
  const Json* list = issues != nullptr && issues->is_object() ? Member(*issues, "messages") : nullptr;
  if (list != nullptr && list->is_array()) {
    for (const Json& k : *list) {
      if (!k.is_object()) continue;
      ValidationMessage m;
      m.code = k.value("code", std::string("UNKNOWN"));
      m.message = k.value("message", std::string());
      m.severity = Severity(std::clamp(k.value("severity", 0), 0, 3));
      if (k.contains("pointer") && k["pointer"].is_string()) {
        const std::string& p = k["pointer"].get_ref<const std::string&>();
        const std::string& b = copy.buffer_pointer;
        if (!b.empty() && (p == b || p.compare(0, b.size() + 1, b + "/") == 0)) continue;  // the copy's buffer
        m.pointer = MapPointer(p, copy);
      } else if (k.contains("offset") && k["offset"].is_number_unsigned()) {
        m.offset = k["offset"].get<uint64_t>();
      } else {
        m.pointer = "";
      }
      // Listed once when both sides report it; the Khronos validator's own
      // repeats (one message per element) all stay.
      if (CopyArtefact(m, copy) || seen.count(LocationKey(m)) != 0) continue;
      messages->push_back(std::move(m));
    }
  }
  // What the Khronos report knows that `info` does not; the copy's own buffer left out.
  if (const Json* info = Member(khronos, "info"); info != nullptr && info->is_object()) {
    Json extra = *info;
    for (const char* key : {"version", "minVersion", "generator", "extensionsUsed", "extensionsRequired"}) {
      extra.erase(key);
    }
    if (extra.contains("resources") && extra["resources"].is_array()) {
      Json kept = Json::array();
      for (const Json& r : extra["resources"]) {
        if (!(r.is_object() && r.value("uri", std::string()) == copy.buffer_uri && !copy.buffer_uri.empty())) {
          kept.push_back(r);
        }
      }
      extra["resources"] = kept;
    }
    report->core_info_json = extra.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}

// The Khronos validator's configuration: ignoredIssues, onlyIssues, severityOverrides.
void Configure(const ValidateOptions& options, std::vector<ValidationMessage>* messages) {
  std::vector<ValidationMessage> kept;
  auto listed = [](const std::vector<std::string>& codes, const std::string& code) {
    return std::find(codes.begin(), codes.end(), code) != codes.end();
  };
  for (ValidationMessage& m : *messages) {
    // A validation that stopped early is never hidden.
    const bool internal = m.code == GetIssueType(IssueCode::kInternalError).code;
    if (!internal && listed(options.ignored_issues, m.code)) continue;
    if (!internal && !options.only_issues.empty() && !listed(options.only_issues, m.code)) continue;
    for (const auto& [code, severity] : options.severity_overrides) {
      if (code == m.code) m.severity = severity;
    }
    kept.push_back(std::move(m));
  }
  *messages = std::move(kept);
}

}  // namespace

ValidationReport ValidateBytes(const uint8_t* data, size_t size, const std::string& uri, const std::string& base_dir,
                               const ValidateOptions& options) {
  ValidationReport report;
  report.uri = uri;
  IssueSink sink;  // every message; max_issues applies after merging
  GltfInput input;
  DecodedCopy copy;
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
      CheckDocument(input.root, &resources, &sink, &report.info, &input, options.core_rules ? &copy : nullptr);
    }
  } catch (const std::exception& e) {  // out of memory; a bug. Report, don't crash.
    sink.Add(IssueCode::kInternalError, "", {{"error", e.what()}});
  }
  std::vector<ValidationMessage> messages = sink.TakeMessages();
  if (options.core_rules) {
    try {
      CheckCoreRules(data, size, uri, base_dir, options, input, copy, &messages, &report);
    } catch (const std::exception& e) {
      ValidationMessage m;
      m.code = GetIssueType(IssueCode::kInternalError).code;
      m.message = FormatIssueMessage(IssueCode::kInternalError, {{"error", e.what()}});
      m.pointer = "";
      messages.push_back(std::move(m));
    }
  }
  Configure(options, &messages);
  for (const ValidationMessage& m : messages) {
    int* counts[4] = {&report.num_errors, &report.num_warnings, &report.num_infos, &report.num_hints};
    ++*counts[int(m.severity)];
  }
  if (options.max_issues > 0 && messages.size() > size_t(options.max_issues)) {
    messages.resize(size_t(options.max_issues));
    report.truncated = true;
  }
  report.messages = std::move(messages);
  if (options.write_timestamp) report.validated_at = NowIso8601();
  return report;
}

Result<ValidationReport> ValidateFile(const std::string& path, const ValidateOptions& options) {
  std::ifstream file(path, std::ios::binary);
  std::error_code ec;
  if (!file || std::filesystem::is_directory(path, ec)) return IoError("cannot open '" + path + "'");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) return IoError("cannot read '" + path + "'");
  file.close();  // not inherited by the Khronos validator's process
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return ValidateBytes(bytes.data(), bytes.size(), path, base_dir, options);
}

}  // namespace splinemesh::validator
