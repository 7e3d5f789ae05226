// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Untrusted input: every strict prefix, every single-bit flip and random
// multi-byte damage of a valid GLB and a valid .gltf must give a report (with
// well-formed messages, see ValidateChecked), never a crash or a hang. Also
// hostile JSON: deep nesting, huge numbers and counts. Run under
// SPLINEMESH_SANITIZE=ON to catch memory errors too.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "test_assets.h"
#include "validate.h"

namespace splinemesh::validator::test {
namespace {

std::vector<uint8_t> Bytes(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

// The complete report's path up to running the Khronos validator: the decoded
// copy is built from the damaged input, then the run stops at once (no
// validator folder) with CORE_RULES_NOT_CHECKED.
ValidateOptions WithDecodedCopy() {
  ValidateOptions o;
  o.core_rules = true;
  o.khronos_validator = "";
  return o;
}

void ExpectReportOnEveryPrefix(const std::vector<uint8_t>& bytes, const std::string& uri) {
  for (size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + long(n));
    ValidationReport r = ValidateChecked(prefix, uri, "", nullptr, WithDecodedCopy());
    EXPECT_TRUE(HasErrors(r)) << uri << " prefix of " << n << " bytes gave no error";
    if (::testing::Test::HasFailure()) return;
  }
}

void ExpectReportOnEveryBitFlip(const std::vector<uint8_t>& bytes, const std::string& uri) {
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::vector<uint8_t> damaged = bytes;
    damaged[i] ^= uint8_t(1u << (i % 8));
    ValidateChecked(damaged, uri, "", nullptr, WithDecodedCopy());
    if (::testing::Test::HasFailure()) return;
  }
}

void ExpectReportOnRandomDamage(const std::vector<uint8_t>& bytes, const std::string& uri, uint32_t seed) {
  std::mt19937 rng(seed);
  for (int round = 0; round < 600; ++round) {
    std::vector<uint8_t> damaged = bytes;
    const int edits = 1 + int(rng() % 8);
    for (int e = 0; e < edits && !damaged.empty(); ++e) {
      const size_t at = rng() % damaged.size();
      switch (rng() % 4) {
        case 0: damaged[at] = uint8_t(rng()); break;
        case 1: damaged.erase(damaged.begin() + long(at)); break;
        case 2: damaged.insert(damaged.begin() + long(at), uint8_t(rng())); break;
        default: damaged[at] = uint8_t(rng() % 2 ? 0xFF : 0x00); break;
      }
    }
    ValidateChecked(damaged, uri, "", nullptr, WithDecodedCopy());
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(Robustness, GlbPrefixes) { ExpectReportOnEveryPrefix(ToGlb(MakeAsset(Icosahedron())), "x.glb"); }

TEST(Robustness, GltfPrefixes) { ExpectReportOnEveryPrefix(ToGltf(MakeAsset(Tetrahedron())), "x.gltf"); }

TEST(Robustness, GlbBitFlips) { ExpectReportOnEveryBitFlip(ToGlb(MakeAsset(Icosahedron())), "x.glb"); }

TEST(Robustness, GltfBitFlips) { ExpectReportOnEveryBitFlip(ToGltf(MakeAsset(Tetrahedron())), "x.gltf"); }

TEST(Robustness, GlbRandomDamage) { ExpectReportOnRandomDamage(ToGlb(MakeAsset(Icosahedron())), "x.glb", 1); }

TEST(Robustness, GltfRandomDamage) { ExpectReportOnRandomDamage(ToGltf(MakeAsset(Icosahedron())), "x.gltf", 2); }

TEST(Robustness, StreamBytesDamagedInsideAValidGlb) {
  // Damage only the stream, so the decoder sees every kind of bad input
  // while the container and JSON stay valid.
  Asset a = MakeAsset(Icosahedron());
  std::mt19937 rng(3);
  for (int round = 0; round < 1000; ++round) {
    Asset damaged = a;
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) damaged.bin[damaged.stream_offset + rng() % a.stream.size()] = uint8_t(rng());
    ValidationReport r = ValidateChecked(ToGlb(damaged), "x.glb", "", &damaged.gltf);
    if (::testing::Test::HasFailure()) return;
    // Whatever happened, the stream is the only thing that can be wrong.
    for (const ValidationMessage& m : r.messages) {
      EXPECT_EQ(m.code.rfind("EXT_BSPLINE_", 0), 0u) << m.code << ": " << m.message;
    }
  }
}

TEST(Robustness, DeeplyNestedJson) {
  const size_t depth = 200000;
  std::string open(depth, '['), close(depth, ']');
  EXPECT_TRUE(HasErrors(ValidateChecked(Bytes(open), "x.gltf")));
  EXPECT_TRUE(HasErrors(ValidateChecked(Bytes(open + close), "x.gltf")));
  const std::string nested = "{\"meshes\": [{\"primitives\": [{\"extensions\": {\"EXT_bspline_mesh_compression\": " +
                             open + close + "}}]}]}";
  ValidationReport r = ValidateChecked(Bytes(nested), "x.gltf");
  EXPECT_TRUE(HasErrors(r));
}

TEST(Robustness, HostileNumbersAndCounts) {
  Asset a = MakeAsset(Tetrahedron());
  a.gltf["accessors"][0]["count"] = 18446744073709551615ull;
  a.gltf["accessors"][1]["count"] = -5;
  a.gltf["accessors"][0]["min"] = {-1e308, 1e308, 0};
  a.gltf["buffers"][0]["byteLength"] = 18446744073709551615ull;
  a.gltf["bufferViews"][0]["byteLength"] = 18446744073709551615ull;
  ValidationReport r = ValidateChecked(ToGltf(a), "x.gltf", "", &a.gltf);
  EXPECT_TRUE(HasErrors(r));
  // A number beyond double range is a JSON error, not an exception.
  EXPECT_TRUE(HasErrors(ValidateChecked(Bytes("{\"accessors\": [{\"count\": 1e99999}]}"), "x.gltf")));
}

// The decoded copy checks counts against the stream before it sizes anything:
// a VEC2 or VEC4 count that wraps to the vertex count when multiplied is not
// filled (it once overflowed the copy's buffer).
TEST(Robustness, WrappingCountsInTheDecodedCopy) {
  Mesh m = Tetrahedron();
  MeshAttribute uv{AttributeKind::kTexcoord, ComponentType::kFloat, false, 2, 0, {}};
  MeshAttribute color{AttributeKind::kColor, ComponentType::kFloat, false, 4, 0, {}};
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    uv.values.insert(uv.values.end(), {0.25 * v, 0.5});
    color.values.insert(color.values.end(), {0.5, 0.5, 0.5, 1.0});
  }
  m.attributes = {uv, color};
  AssetOptions o;
  o.normals = false;
  Asset a = MakeAsset(m, o);
  const uint64_t nv = m.num_vertices();
  Json& prim = a.gltf["meshes"][0]["primitives"][0];
  a.gltf["accessors"].push_back({{"componentType", 5126}, {"count", (uint64_t(1) << 63) + nv}, {"type", "VEC2"}});
  a.gltf["accessors"].push_back({{"componentType", 5126}, {"count", (uint64_t(1) << 62) + nv}, {"type", "VEC4"}});
  prim["attributes"]["TEXCOORD_0"] = 2;
  prim["attributes"]["COLOR_0"] = 3;
  prim["extensions"][kExtensionName]["attributes"]["TEXCOORD_0"] = 1;
  prim["extensions"][kExtensionName]["attributes"]["COLOR_0"] = 2;
  ValidateOptions copy;
  copy.core_rules = true;
  copy.khronos_validator = "";
  const ValidationReport r = ValidateChecked(ToGltf(a), "x.gltf", "", &a.gltf, copy);
  int mismatches = 0;
  for (const ValidationMessage& msg : r.messages) mismatches += msg.code == "EXT_BSPLINE_ATTRIBUTE_COUNT_MISMATCH";
  EXPECT_EQ(mismatches, 2) << ReportToText(r);
}

TEST(Robustness, ManyPrimitivesShareOneStream) {
  // Each stream is decoded once, however many primitives point at it.
  Asset a = MakeAsset(Icosahedron());
  const Json prim = a.gltf["meshes"][0]["primitives"][0];
  for (int i = 0; i < 2000; ++i) a.gltf["meshes"][0]["primitives"].push_back(prim);
  ValidationReport r = ValidateChecked(ToGltf(a), "x.gltf", "", &a.gltf);
  EXPECT_EQ(r.num_errors, 0);
  EXPECT_EQ(r.info.compressed_primitives.size(), 2001u);
}

TEST(Robustness, ManyViewsOverOneStream) {
  // Streams are cached by byte range, so views that alias one stream cost one decode.
  Asset a = MakeAsset(Icosahedron());
  const Json view = a.gltf["bufferViews"][0];
  const Json prim = a.gltf["meshes"][0]["primitives"][0];
  for (int i = 0; i < 2000; ++i) {
    a.gltf["bufferViews"].push_back(view);
    Json p = prim;
    p["extensions"][kExtensionName]["bufferView"] = a.gltf["bufferViews"].size() - 1;
    a.gltf["meshes"][0]["primitives"].push_back(p);
  }
  ValidationReport r = ValidateChecked(ToGltf(a), "x.gltf", "", &a.gltf);
  EXPECT_EQ(r.num_errors, 0);
  EXPECT_EQ(r.info.compressed_primitives.size(), 2001u);
  EXPECT_EQ(r.info.compressed_primitives.back().buffer_view, 2001);
}

TEST(Robustness, InvalidUtf8InJson) {
  EXPECT_TRUE(HasErrors(ValidateChecked(Bytes("{\"asset\": {\"generator\": \"\xff\xfe\"}}"), "x.gltf")));
}

}  // namespace
}  // namespace splinemesh::validator::test
