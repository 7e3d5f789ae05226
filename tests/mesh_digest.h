// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The digest tests/golden/*.digest records of a decoded mesh: FNV-1a over
// its positions' and indices' bytes. Header-only, so that the decoder-only
// test uses it without the test support library.
#ifndef SPLINEMESH_TESTS_MESH_DIGEST_H_
#define SPLINEMESH_TESTS_MESH_DIGEST_H_

#include <cstddef>
#include <cstdint>

#include "splinemesh/splinemesh.h"

namespace splinemesh::test {

inline uint64_t Digest(const Mesh& m) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a
  auto add = [&](const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  add(m.positions.data(), m.positions.size() * 4);
  add(m.indices.data(), m.indices.size() * 4);
  return h;
}

}  // namespace splinemesh::test

#endif  // SPLINEMESH_TESTS_MESH_DIGEST_H_
