// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// libFuzzer target: the validator on GLB or glTF bytes (the first byte picks
// how the name reads, so both parsers are reached whatever the content), and
// both report writers. The complete report's decoded copy is built too (the
// Khronos validator itself is not run: no validator folder).
#include <cstddef>
#include <cstdint>
#include <string>

#include "validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string uri = size > 0 && (data[0] & 1) ? "fuzz.glb" : "fuzz.gltf";
  // External URIs resolve into a directory that does not exist.
  splinemesh::validator::ValidateOptions options;
  options.core_rules = true;
  options.khronos_validator = "";
  const splinemesh::validator::ValidationReport r =
      splinemesh::validator::ValidateBytes(data, size, uri, "/nonexistent-splinemesh-fuzz", options);
  (void)splinemesh::validator::ReportToJson(r);
  (void)splinemesh::validator::ReportToText(r);
  return 0;
}
