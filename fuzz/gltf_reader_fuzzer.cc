// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// libFuzzer target: the converter's glTF reader (tinygltf with the
// converter's index patching) and the decoding of every compressed
// primitive of what it reads (what `splinemesh decode` does before writing).
#include <cstddef>
#include <cstdint>
#include <string>

#include "gltf_io.h"
#include "gltf_transcode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto in = splinemesh::LoadGltfFromBytes(std::string(reinterpret_cast<const char*>(data), size),
                                          "/nonexistent-splinemesh-fuzz", "fuzz");
  if (!in.ok()) return 0;
  splinemesh::TranscodeReport report;
  (void)splinemesh::DecodeModel(in->model, &report);
  return 0;
}
