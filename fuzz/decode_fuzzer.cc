// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// libFuzzer target: Decode on arbitrary bytes, whole and as a progressive
// prefix with a layer count. A decoded mesh must be well formed (indices in
// range, finite positions): anything else is a silently wrong output.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "splinemesh/splinemesh.h"

namespace {

void CheckMesh(const splinemesh::Mesh& m) {
  const uint32_t n = m.num_vertices();
  for (uint32_t i : m.indices) {
    if (i >= n) __builtin_trap();
  }
  for (float x : m.positions) {
    if (!std::isfinite(x)) __builtin_trap();
  }
  if (m.indices.size() % 3 != 0) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto whole = splinemesh::Decode(data, size);
  if (whole.ok()) CheckMesh(*whole);
  splinemesh::DecodeOptions o;
  o.allow_prefix = true;
  o.layers = int(size % 19);  // 0 (all) .. 18, past the 16 + 16 layers a stream can have
  auto prefix = splinemesh::Decode(data, size, o);
  if (prefix.ok()) CheckMesh(*prefix);
  // A whole stream that decodes also decodes as a prefix of itself.
  splinemesh::DecodeOptions as_prefix;
  as_prefix.allow_prefix = true;
  if (whole.ok() && !splinemesh::Decode(data, size, as_prefix).ok()) __builtin_trap();
  // With a cache kept from input to input (a progressive loader's), the
  // same outcome and the same mesh.
  static splinemesh::DecodeCache cache(2);
  splinemesh::DecodeOptions c = o;
  c.cache = &cache;
  auto cached = splinemesh::Decode(data, size, c);
  if (cached.ok() != prefix.ok()) __builtin_trap();
  if (cached.ok()) {
    // Bit for bit (a NaN attribute value equals itself here).
    auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
    };
    if (!same(cached->positions, prefix->positions) || !same(cached->indices, prefix->indices)) __builtin_trap();
    if (cached->attributes.size() != prefix->attributes.size()) __builtin_trap();
    for (size_t i = 0; i < cached->attributes.size(); ++i) {
      if (!same(cached->attributes[i].values, prefix->attributes[i].values)) __builtin_trap();
    }
  } else if (cached.status().code() != prefix.status().code()) {
    __builtin_trap();
  }
  return 0;
}
