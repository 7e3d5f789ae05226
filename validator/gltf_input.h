// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal: the first stage of validation. Splits a GLB file into its JSON and
// BIN chunks (bounds-checked; the checks and codes follow the Khronos
// validator's glb_reader.dart) and parses the JSON with nlohmann-json.
#ifndef SPLINEMESH_VALIDATOR_GLTF_INPUT_H_
#define SPLINEMESH_VALIDATOR_GLTF_INPUT_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "issue_sink.h"
#include "json_util.h"

namespace splinemesh::validator {

struct GltfInput {
  bool is_glb = false;
  bool has_json = false;  // `root` holds the parsed JSON (of any type)
  Json root;
  // The BIN chunk of a GLB, pointing into the caller's bytes.
  bool has_bin = false;
  const uint8_t* bin = nullptr;
  size_t bin_size = 0;
  uint64_t bin_offset = 0;  // of the chunk data in the file
};

// True when the bytes start with the GLB magic "glTF", or `uri` ends in
// ".glb" (any case): such input is read as GLB, anything else as JSON.
bool LooksLikeGlb(const uint8_t* data, size_t size, const std::string& uri);

// Reads a whole .glb file. Reports GLB_* issues (byte offsets) and
// INVALID_JSON; fills `in` with what could be recovered. Safe on any bytes.
void ReadGlb(const uint8_t* data, size_t size, IssueSink* sink, GltfInput* in);

// Parses `size` bytes of JSON found at `file_offset` in the file; on a syntax
// error reports INVALID_JSON at the offset of the error. Safe on any bytes.
void ReadJson(const uint8_t* data, size_t size, uint64_t file_offset, IssueSink* sink, GltfInput* in);

}  // namespace splinemesh::validator

#endif  // SPLINEMESH_VALIDATOR_GLTF_INPUT_H_
