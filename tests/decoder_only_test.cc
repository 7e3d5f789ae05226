// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The decoder-only library (splinemesh_decoder: no METIS, no encoder) links
// on its own and decodes every golden stream to its recorded digest, and
// inspects and rejects what it should. This test links nothing else.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "splinemesh/splinemesh.h"

namespace splinemesh {
namespace {

uint64_t Digest(const Mesh& m) {  // as tests/golden_test.cc records it
  uint64_t h = 14695981039346656037ull;  // FNV-1a
  auto add = [&](const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  add(m.positions.data(), m.positions.size() * 4);
  add(m.indices.data(), m.indices.size() * 4);
  return h;
}

TEST(DecoderOnly, DecodesTheGoldenStreams) {
  const std::filesystem::path dir = std::filesystem::path(SPLINEMESH_SOURCE_DIR) / "tests" / "golden";
  int streams = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".splm") continue;
    SCOPED_TRACE(entry.path().string());
    std::ifstream f(entry.path(), std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    auto mesh = Decode(bytes.data(), bytes.size());
    ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
    uint64_t digest = 0;
    std::ifstream(std::filesystem::path(entry.path()).replace_extension(".digest")) >> std::hex >> digest;
    EXPECT_EQ(Digest(*mesh), digest);
    auto stats = Inspect(bytes.data(), bytes.size(), InspectDepth::kStructure);
    ASSERT_TRUE(stats.ok()) << stats.status().ToString();
    EXPECT_EQ(stats->num_vertices, mesh->num_vertices());
    EXPECT_FALSE(Decode(bytes.data(), bytes.size() - 1).ok());
    ++streams;
  }
  EXPECT_GE(streams, 4);
}

}  // namespace
}  // namespace splinemesh
