// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// libFuzzer target: Inspect at both depths. What the structure pass accepts
// the header pass accepts too, with the same counts.
#include <cstddef>
#include <cstdint>

#include "splinemesh/splinemesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using splinemesh::InspectDepth;
  auto headers = splinemesh::Inspect(data, size, InspectDepth::kHeaders);
  auto structure = splinemesh::Inspect(data, size, InspectDepth::kStructure);
  if (structure.ok()) {
    if (!headers.ok()) __builtin_trap();
    if (headers->num_vertices != structure->num_vertices || headers->bspline.layer_prefix != structure->bspline.layer_prefix) {
      __builtin_trap();
    }
  }
  return 0;
}
