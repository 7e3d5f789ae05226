// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The digest tests/golden/*.digest records of a decoded mesh: FNV-1a over
// its positions' and indices' bytes, then its attributes' values. Header-only, so that the decoder-only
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
  // Stream 1.3 attributes: every value as its component type's bytes.
  for (const MeshAttribute& a : m.attributes) {
    for (double x : a.values) {
      switch (a.type) {
        case ComponentType::kFloat: { const float f = float(x); add(&f, 4); break; }
        case ComponentType::kInt8: { const int8_t v = int8_t(x); add(&v, 1); break; }
        case ComponentType::kUint8: { const uint8_t v = uint8_t(x); add(&v, 1); break; }
        case ComponentType::kInt16: { const int16_t v = int16_t(x); add(&v, 2); break; }
        case ComponentType::kUint16: { const uint16_t v = uint16_t(x); add(&v, 2); break; }
        case ComponentType::kUint32: { const uint32_t v = uint32_t(x); add(&v, 4); break; }
      }
    }
  }
  return h;
}

}  // namespace splinemesh::test

#endif  // SPLINEMESH_TESTS_MESH_DIGEST_H_
