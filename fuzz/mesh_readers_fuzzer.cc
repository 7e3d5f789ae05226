// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// libFuzzer target: the OBJ, PLY and STL readers on the same bytes, and the
// welding every command does next. What a reader accepts must be well formed.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "mesh_io.h"

namespace {

void Check(const splinemesh::Result<splinemesh::MeshData>& r) {
  if (!r.ok()) return;
  for (uint32_t i : r->indices) {
    if (i >= r->num_vertices()) __builtin_trap();
  }
  const splinemesh::Mesh welded = splinemesh::WeldedMesh(*r);
  const uint32_t n = welded.num_vertices();
  for (uint32_t i : welded.indices) {
    if (i >= n) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Check(splinemesh::ReadObj(bytes));
  Check(splinemesh::ReadPly(bytes));
  Check(splinemesh::ReadStl(bytes));
  return 0;
}
