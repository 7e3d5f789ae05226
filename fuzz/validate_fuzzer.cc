// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// libFuzzer target: the validator on GLB or glTF bytes (the first byte picks
// how the name reads, so both parsers are reached whatever the content), and
// both report writers.
#include <cstddef>
#include <cstdint>
#include <string>

#include "validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string uri = size > 0 && (data[0] & 1) ? "fuzz.glb" : "fuzz.gltf";
  // External URIs resolve into a directory that does not exist.
  const splinemesh::validator::ValidationReport r = splinemesh::validator::ValidateBytes(data, size, uri, "/nonexistent-splinemesh-fuzz");
  (void)splinemesh::validator::ReportToJson(r);
  (void)splinemesh::validator::ReportToText(r);
  return 0;
}
