// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Untrusted streams: every strict prefix, hundreds of bit-flipped copies,
// appended bytes, wrong magic and version give a Status or a valid mesh,
// never a crash or a hang. CI runs this suite under ASan and UBSan too.
#include <gtest/gtest.h>

#include <random>

#include "splinemesh/splinemesh.h"
#include "test_meshes.h"

namespace splinemesh {
namespace {

// A decoded mesh must at least be internally consistent.
void ExpectValid(const Result<Mesh>& m) {
  if (!m.ok()) return;
  const uint32_t n = m->num_vertices();
  ASSERT_EQ(m->positions.size() % 3, 0u);
  ASSERT_EQ(m->indices.size() % 3, 0u);
  for (uint32_t i : m->indices) ASSERT_LT(i, n);
}

std::vector<uint8_t> EncodeOrDie(const Mesh& mesh) {
  auto e = Encode(mesh, EncodeOptions());
  EXPECT_TRUE(e.ok()) << e.status().ToString();
  return e.ok() ? e->bytes : std::vector<uint8_t>();
}

TEST(Robustness, EveryStrictPrefixIsAnError) {
  // Several kinds of streams: closed, open with seams, non-manifold.
  for (const Mesh& mesh : {test::Icosphere(2), test::SplitSeams(), test::WithDegenerateFaces(), test::Bowtie()}) {
    const std::vector<uint8_t> bytes = EncodeOrDie(mesh);
    ASSERT_TRUE(Decode(bytes.data(), bytes.size()).ok());
    for (size_t n = 0; n < bytes.size(); ++n) {
      auto r = Decode(bytes.data(), n);
      EXPECT_FALSE(r.ok()) << "prefix of " << n << " of " << bytes.size() << " bytes decoded";
      ExpectValid(r);
      auto info = Inspect(bytes.data(), n);
      (void)info;
    }
  }
}

TEST(Robustness, BitFlipsNeverCrash) {
  const Mesh mesh = test::Concat({test::Icosphere(3), test::HolePlate(2), test::Disc(5, 12)});
  const std::vector<uint8_t> bytes = EncodeOrDie(mesh);
  std::mt19937 rng(12345);
  int errors = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<uint8_t> bad = bytes;
    const int flips = 1 + int(rng() % 4);
    for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= uint8_t(1u << (rng() % 8));
    auto r = Decode(bad.data(), bad.size());
    ExpectValid(r);
    errors += !r.ok();
  }
  // Most flips must be detected; a flip in a coded residual may still
  // decode to a valid (different) mesh, which is allowed.
  EXPECT_GT(errors, 100);
}

// A bspline stream with every kind of refinement layer: strict prefixes
// (whole-stream and prefix mode) and bit flips in its refine section.
TEST(Robustness, RefinedBsplineStreams) {
  const Mesh mesh = test::Concat({test::Icosphere(2), test::Disc(4, 10)});
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = 4;
  o.grid = 6;
  o.layers = 2;
  o.control_bytes = 200;
  o.refine_step = 0.004;
  o.refine_splits = 2;
  o.refine_sparse = 0.05;
  auto e = Encode(mesh, o);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  ASSERT_EQ(e->stats.bspline.refine_layers, 4u);
  const std::vector<uint8_t>& bytes = e->bytes;
  const size_t control_end = e->layer_prefix[1];
  DecodeOptions prefix;
  prefix.allow_prefix = true;
  for (size_t n = 0; n < bytes.size(); ++n) {
    auto r = Decode(bytes.data(), n);
    if (n != control_end) {
      EXPECT_FALSE(r.ok()) << n;
    }
    ExpectValid(r);
    auto p = Decode(bytes.data(), n, prefix);
    if (n >= control_end) {
      EXPECT_TRUE(p.ok()) << n << ": " << p.status().ToString();
    }
    ExpectValid(p);
  }
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<uint8_t> bad = bytes;
    const int flips = 1 + int(rng() % 3);
    for (int f = 0; f < flips; ++f) bad[control_end + rng() % (bad.size() - control_end)] ^= uint8_t(1u << (rng() % 8));
    ExpectValid(Decode(bad.data(), bad.size()));
    for (int layers = 3; layers <= 6; ++layers) {
      DecodeOptions d;
      d.layers = layers;
      ExpectValid(Decode(bad.data(), bad.size(), d));
    }
  }
}

TEST(Robustness, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bytes(6 + rng() % 200);
    for (auto& b : bytes) b = uint8_t(rng());
    // A valid preamble so that the section parsers are reached.
    const uint8_t pre[6] = {'S', 'P', 'L', 'M', kStreamVersionMajor, 0};
    std::copy(pre, pre + 6, bytes.begin());
    ExpectValid(Decode(bytes.data(), bytes.size()));
  }
}

TEST(Robustness, DistinctErrorCodes) {
  const std::vector<uint8_t> good = EncodeOrDie(test::Icosphere(1));
  auto code = [](const std::vector<uint8_t>& b) { return Decode(b.data(), b.size()).status().code(); };

  EXPECT_EQ(Decode(nullptr, 0).status().code(), StatusCode::kTruncated);
  std::vector<uint8_t> b = good;
  b[0] = 'X';
  EXPECT_EQ(code(b), StatusCode::kCorrupt);  // not a splinemesh stream
  b = good;
  b[4] = kStreamVersionMajor + 1;
  EXPECT_EQ(code(b), StatusCode::kUnsupportedVersion);
  b = good;
  b[5] = kStreamVersionMinor + 1;
  EXPECT_EQ(code(b), StatusCode::kUnsupportedVersion);
  b = good;
  b.resize(b.size() - 1);
  EXPECT_EQ(code(b), StatusCode::kTruncated);
  b = good;
  b.push_back(0);  // a byte after the last section
  EXPECT_EQ(code(b), StatusCode::kTrailingData);
  b = good;
  b.insert(b.end(), {0x85, 0x01, 0x00});  // an optional section is skipped
  EXPECT_TRUE(Decode(b.data(), b.size()).ok());
  b = good;
  b.insert(b.end(), {0x09, 0x01, 0x00});  // a required section after the last one
  EXPECT_EQ(code(b), StatusCode::kTrailingData);
  b = good;
  b.insert(b.end(), {0x00, 0x00});
  EXPECT_EQ(code(b), StatusCode::kTrailingData);
  b = good;
  const size_t after_header = 8 + good[7];
  b.insert(b.begin() + after_header, {0x09, 0x01, 0x00});  // an unknown required section inside
  EXPECT_EQ(code(b), StatusCode::kCorrupt);
}

// The payload-size bound on the face count must admit the most compressible
// real meshes: a regular torus (every vertex of degree 6) codes its 180k
// faces in a few hundred bytes (the first bound, 512 faces per byte,
// rejected a 2M-face subdivided mesh).
TEST(Robustness, RegularMeshesPassThePayloadBound) {
  const Mesh torus = test::Torus(300, 300);
  EncodeOptions o;
  o.position_bits = 4;
  auto enc = Encode(torus, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->indices.size(), torus.indices.size());
  size_t connectivity = 0;
  for (const SectionSize& sec : enc->stats.sections) {
    if (sec.name == "connectivity") connectivity = sec.bytes;
  }
  ASSERT_GT(connectivity, 0u);
  EXPECT_LT(connectivity + 16, torus.num_faces() / 512) << "no longer tests the old bound";
}

TEST(Robustness, AbsurdCountsAreRejectedBeforeAllocating) {
  // A valid stream whose header declares 2^40 vertices: a limit error, not
  // an allocation.
  const std::vector<uint8_t> good = EncodeOrDie(test::Icosphere(1));
  ASSERT_EQ(good[6], 1);  // the header section comes first
  const size_t header_end = 8 + good[7];
  std::vector<uint8_t> s(good.begin(), good.begin() + 6);
  const std::vector<uint8_t> header = {0x00, 0x80, 0x80, 0x80, 0x80, 0x80, 0x20, 0x01, 0x01};
  s.push_back(1);
  s.push_back(uint8_t(header.size()));
  s.insert(s.end(), header.begin(), header.end());
  s.insert(s.end(), good.begin() + header_end, good.end());
  EXPECT_EQ(Decode(s.data(), s.size()).status().code(), StatusCode::kLimitExceeded);
  // A connectivity section declaring far more faces than its bytes can hold
  // (the sections after it kept as they were).
  ASSERT_EQ(good[header_end], 2);
  size_t pos = header_end + 1, length = 0;
  for (int shift = 0;; shift += 7) {
    length |= size_t(good[pos] & 0x7f) << shift;
    if (!(good[pos++] & 0x80)) break;
  }
  std::vector<uint8_t> t(good.begin(), good.begin() + header_end);
  const std::vector<uint8_t> conn = {0x04, 0x00, 0x80, 0x80, 0x80, 0x80, 0x01, 0x01, 0x00};
  t.push_back(2);
  t.push_back(uint8_t(conn.size()));
  t.insert(t.end(), conn.begin(), conn.end());
  t.insert(t.end(), good.begin() + pos + length, good.end());
  EXPECT_EQ(Decode(t.data(), t.size()).status().code(), StatusCode::kLimitExceeded);
}

}  // namespace
}  // namespace splinemesh
