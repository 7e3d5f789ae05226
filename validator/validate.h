// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh validator: checks glTF 2.0 files (.gltf JSON or .glb binary) that
// use EXT_bspline_mesh_compression and reports the way the Khronos
// glTF-Validator does: a JSON report with "uri", "mimeType",
// "validatorVersion", "validatedAt", "issues" {numErrors, numWarnings,
// numInfos, numHints, messages[], truncated} and "info".
//
// What it checks: the GLB container, JSON syntax, and the JSON structure that
// the extension's rules touch (the meshes and primitives, the accessors,
// buffer views and buffers they reference); then every rule of the extension
// (see issues.h; every issue comes from that catalog): declarations in
// extensionsUsed / extensionsRequired, the extension object, the primitive's
// mode, indices and attributes, and the stream itself, which is decoded and
// compared with the accessors (counts, POSITION min/max, index range, and
// an uncompressed fallback when the extension is optional). These are the
// spec's "JSON validity rules" (spec/README.md).
//
// With ValidateOptions::core_rules, the report is complete: the Khronos
// glTF-Validator (npm gltf-validator, run with node) checks every core glTF
// 2.0 rule on a decoded copy of the file in which the compressed primitives'
// accessors hold the decoded data (decoded_copy.h), and its messages are
// merged into the report with pointers that name the objects of the original
// file. The few messages that only the copy causes are left out: the
// extension reported as unsupported, the streams' buffer views reported as
// unused, and byte offsets into a rewritten copy (the container and JSON
// syntax of the original are checked here). A message both tools report at
// the same place is listed once.
//
// Untrusted input: every function here is safe on arbitrary bytes (truncated,
// corrupt or hostile files, any JSON). Problems with the input are issues in
// the report, never crashes or exceptions; memory and time stay proportional
// to the input, the external buffers read for it (at most their declared
// byteLength) and the counts that the splinemesh decoder accepts. Each
// distinct stream byte range is decoded once, however many primitives or
// buffer views refer to it.
// External buffer files are read relative to the asset's directory and only
// inside the resource root (ValidateOptions::resource_root); URIs with a
// scheme other than data:, absolute paths and paths that leave the root
// (symbolic links followed) are not read.
//
// Thread safety: all functions are reentrant; nothing is global.
#ifndef SPLINEMESH_VALIDATOR_VALIDATE_H_
#define SPLINEMESH_VALIDATOR_VALIDATE_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "issues.h"
#include "splinemesh/status.h"

namespace splinemesh::validator {

// "splinemesh-validator <major>.<minor>.<patch>", the report's validatorVersion.
extern const char kValidatorVersion[];
// The extension name, "EXT_bspline_mesh_compression".
extern const char kExtensionName[];

struct ValidateOptions {
  // Write "validatedAt" (the current UTC time). Turn off for reproducible reports.
  bool write_timestamp = true;
  // Keep at most this many messages (0: all); the counts still cover every
  // issue and "truncated" is set when some were left out.
  int max_issues = 0;
  // External buffers are read only inside this folder (empty: the asset's
  // folder); see converter/resource_paths.h.
  std::string resource_root;

  // Also check the core glTF 2.0 rules with the Khronos glTF-Validator (see
  // above). It reads the asset's external buffers and images, inside the
  // resource root only. When it cannot run (no node, not installed) the
  // report says so with CORE_RULES_NOT_CHECKED and core.state.
  bool core_rules = false;
  std::string node = "node";     // the node executable (looked up in PATH)
  std::string khronos_validator;  // folder with report.js and node_modules/gltf-validator

  // The Khronos validator's configuration, applied to every message of the
  // report: codes left out, codes kept (empty: all), severities changed.
  std::vector<std::string> ignored_issues;
  std::vector<std::string> only_issues;
  std::vector<std::pair<std::string, Severity>> severity_overrides;
};

// Whether and how the core glTF rules were checked.
struct CoreCheck {
  enum class State { kNotRequested, kChecked, kNotChecked };
  State state = State::kNotRequested;
  std::string validator_version;  // the Khronos report's validatorVersion (kChecked)
  bool decoded_copy = false;      // kChecked: on a decoded copy, not the original bytes
  std::string reason;             // kNotChecked: why
};

// One named part of a stream and its size in bytes (from Inspect()).
struct StreamSection {
  std::string name;
  uint64_t bytes = 0;
};

// Statistics of one primitive that uses the extension ("info.compressedPrimitives").
struct CompressedPrimitiveInfo {
  std::string pointer;       // "/meshes/M/primitives/P"
  int64_t buffer_view = -1;  // the extension's bufferView, -1 if unusable
  uint64_t stream_bytes = 0;
  bool inspected = false;  // the header and section table were read
  bool decoded = false;    // the whole stream decoded
  std::string stream_version;  // "major.minor" from the stream preamble
  std::string mode;            // geometry mode from the stream header
  int position_bits = 0;
  uint32_t vertices = 0;  // decoded vertex count
  uint32_t faces = 0;     // decoded face count
  uint32_t welded_vertices = 0;
  uint32_t components = 0;
  double bits_per_vertex = 0;    // 8 * stream_bytes / vertices
  double bits_per_triangle = 0;  // 8 * stream_bytes / faces
  bool has_fallback = false;     // POSITION and indices accessors both have bufferViews
  std::vector<StreamSection> sections;
};

// The report's "info": what the asset declares, and the compressed primitives.
struct AssetInfo {
  std::string version;      // asset.version
  std::string min_version;  // asset.minVersion, "" if absent
  std::string generator;    // asset.generator, "" if absent
  std::vector<std::string> extensions_used;
  std::vector<std::string> extensions_required;
  uint64_t primitives_count = 0;
  std::vector<CompressedPrimitiveInfo> compressed_primitives;
};

struct ValidationReport {
  std::string uri;
  std::string mime_type;  // "model/gltf+json" or "model/gltf-binary"
  std::string validator_version = kValidatorVersion;
  std::string validated_at;  // ISO 8601 UTC; "" when the timestamp is off
  int num_errors = 0;
  int num_warnings = 0;
  int num_infos = 0;
  int num_hints = 0;
  std::vector<ValidationMessage> messages;  // in the order found
  bool truncated = false;                   // messages were cut at max_issues
  bool has_info = false;  // the JSON root object was read; `info` is meaningful
  AssetInfo info;
  CoreCheck core;
  // The Khronos report's "info" (JSON object text, "" if none) without what
  // `info` says or the copy added: resources, counts of the decoded copy.
  std::string core_info_json;
};

// Validates the glTF or GLB file at `path` (GLB when the file starts with the
// GLB magic or its name ends in .glb). External buffers are read relative to
// the file's directory. Returns the report; fails only with kIoError when
// `path` itself cannot be read. Everything wrong inside the file is an issue.
Result<ValidationReport> ValidateFile(const std::string& path, const ValidateOptions& options = {});

// Validates `size` bytes of a .gltf or .glb file held in memory (GLB when the
// bytes start with the GLB magic or `uri` ends in .glb). `uri` is only echoed
// in the report; relative external buffer URIs are resolved against
// `base_dir` ("" is the current directory). `data` may be null when `size` is
// 0. Never fails: every problem is an issue in the returned report.
ValidationReport ValidateBytes(const uint8_t* data, size_t size, const std::string& uri, const std::string& base_dir,
                               const ValidateOptions& options = {});

// The report as Khronos-style JSON, `indent` spaces per level (negative: one
// line). Keys in the Khronos order; "validatedAt" is left out when empty.
// Strings that are not UTF-8 (a caller's uri) are written with U+FFFD.
std::string ReportToJson(const ValidationReport& report, int indent = 2);

// A short human summary in the style of the Khronos CLI: the uri, the counts,
// one line per message ("Error: CODE: /pointer: message" or "@offset") and
// one line per compressed primitive.
std::string ReportToText(const ValidationReport& report);

// True when the report has at least one error (also counting errors left out
// of `messages` by max_issues).
bool HasErrors(const ValidationReport& report);

// IssueCatalogMarkdown() (issues.h) prints the issue catalog for the spec.

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_VALIDATE_H_
