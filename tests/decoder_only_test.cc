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

#include "mesh_digest.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {
namespace {

using test::Digest;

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
