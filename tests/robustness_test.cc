// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Untrusted streams: every strict prefix, hundreds of bit-flipped copies,
// appended bytes, wrong magic and version give a Status or a valid mesh,
// never a crash or a hang. CI runs this suite under ASan and UBSan too.
//
// With SPLINEMESH_DAMAGE_CORPUS=DIR, the damaged streams the suite decodes
// (DecodeAndRecord) are written to DIR/damage-PID.bin, each with its decode
// options and the native decoder's outcome (status name, or the mesh's
// digest) in DIR/damage-PID.jsonl: the WebAssembly decoder's Node test
// (web/test/node_decode_test.js) checks it gives the same for each.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <unistd.h>

#include "container/stream_format.h"
#include "mesh_digest.h"
#include "splinemesh/splinemesh.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

Result<Mesh> DecodeAndRecord(const uint8_t* data, size_t size, const DecodeOptions& options = DecodeOptions()) {
  Result<Mesh> r = Decode(data, size, options);
  static const char* dir = std::getenv("SPLINEMESH_DAMAGE_CORPUS");
  if (dir == nullptr || *dir == 0) return r;
  static std::ofstream bin, index;
  static uint64_t offset = 0;
  if (!bin.is_open()) {
    // One pair of files per process (ctest runs each test in its own).
    std::filesystem::create_directories(dir);
    const std::string name = std::string(dir) + "/damage-" + std::to_string(::getpid());
    bin.open(name + ".bin", std::ios::binary | std::ios::trunc);
    index.open(name + ".jsonl", std::ios::trunc);
  }
  bin.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  char digest[17];
  std::snprintf(digest, sizeof(digest), "%016llx", r.ok() ? static_cast<unsigned long long>(test::Digest(*r)) : 0ull);
  index << "{\"offset\":" << offset << ",\"size\":" << size << ",\"layers\":" << options.layers
        << ",\"prefix\":" << (options.allow_prefix ? "true" : "false") << ",\"status\":\""
        << (r.ok() ? "OK" : StatusCodeName(r.status().code())) << "\",\"digest\":\"" << (r.ok() ? digest : "") << "\"}\n";
  bin.flush();
  index.flush();
  offset += size;
  return r;
}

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
    auto r = DecodeAndRecord(bad.data(), bad.size());
    ExpectValid(r);
    errors += !r.ok();
  }
  // Most flips must be detected; a flip in a coded residual may still
  // decode to a valid (different) mesh, which is allowed.
  EXPECT_GT(errors, 100);
}

// Mode tg on local frames (stream 1.6): every strict prefix is an error,
// bit flips never crash, and the local frames' flag in a 1.5 stream is
// corrupt.
TEST(Robustness, LocalFrameStreams) {
  const Mesh mesh = test::Concat({test::Icosphere(3), test::HolePlate(2), test::Bowtie()});
  EncodeOptions o;
  o.position_bits = 11;
  o.tangent_ratio = 1.5;
  auto e = Encode(mesh, o);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  const std::vector<uint8_t>& bytes = e->bytes;
  ASSERT_TRUE(Decode(bytes.data(), bytes.size()).ok());
  for (size_t n = 0; n < bytes.size(); ++n) {
    auto r = DecodeAndRecord(bytes.data(), n);
    EXPECT_FALSE(r.ok()) << "prefix of " << n << " of " << bytes.size() << " bytes decoded";
  }
  std::mt19937 rng(777);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bad = bytes;
    const int flips = 1 + int(rng() % 3);
    for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= uint8_t(1u << (rng() % 8));
    ExpectValid(DecodeAndRecord(bad.data(), bad.size()));
  }
  std::vector<uint8_t> old = bytes;
  old[5] = 5;
  auto r = Decode(old.data(), old.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().ToString();
}

// The geometry section's extremes a decoder of 1.6 must survive: the
// largest lattice, the largest and smallest steps, zero steps, a fine
// lattice without the local flag. Written into a real stream's header
// fields (the residuals then decode to something else, or fail).
TEST(Robustness, LocalFrameExtremes) {
  EncodeOptions o;
  o.position_bits = 12;
  o.tangent_ratio = 1.5;
  auto e = Encode(test::Concat({test::Icosphere(2), test::Disc(3, 8)}), o);
  ASSERT_TRUE(e.ok());
  // The geometry section's payload: bits, min, range, flags, then the steps.
  const std::vector<uint8_t>& bytes = e->bytes;
  std::vector<Section> sections;
  ASSERT_TRUE(ReadSections(bytes.data(), bytes.size(), &sections).ok());
  const Section* gs = FindSection(sections, kSectionGeometryTg);
  ASSERT_NE(gs, nullptr);
  ASSERT_GE(gs->size, 22u) << "bits, box, flags and the two steps";
  const size_t geometry = gs->offset;
  ASSERT_EQ(bytes[geometry + 17] & 16, 16) << "the local flag";
  // Each patch, and the header check it must (or must not) trip: a value the
  // format allows passes the header (the residuals after it may still fail
  // for other reasons), one it forbids fails there.
  struct Patch {
    size_t offset;
    std::vector<uint8_t> value;
    bool allowed;
    const char* message;  // the header check's
  };
  const uint8_t no_local = uint8_t(bytes[geometry + 17] & ~16);
  const std::vector<Patch> patches = {
      {0, {24}, true, "position bits"},                  // the largest lattice
      {0, {25}, false, "position bits 25 outside 1..24"},  // beyond it
      {18, {0xff, 0xff}, true, "step of 0"},             // normal step 65535
      {20, {0xff, 0xff}, true, "step of 0"},             // tangent step 65535
      {18, {1, 0, 1, 0}, true, "step of 0"},             // both steps 1
      {18, {0, 0}, false, "a local frame step of 0"},    // a zero step
      {20, {0, 0}, false, "a local frame step of 0"},
      {17, {no_local}, true, "unknown flags"},           // no local flag: read as the grid
  };
  for (const Patch& p : patches) {
    SCOPED_TRACE("offset " + std::to_string(p.offset) + ": " + p.message);
    std::vector<uint8_t> bad = bytes;
    std::copy(p.value.begin(), p.value.end(), bad.begin() + std::ptrdiff_t(geometry + p.offset));
    auto r = DecodeAndRecord(bad.data(), bad.size());
    ExpectValid(r);
    const std::string why = r.ok() ? "" : r.status().ToString();
    if (p.allowed) {
      EXPECT_EQ(why.find(p.message), std::string::npos) << why;
    } else {
      ASSERT_FALSE(r.ok());
      EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << why;
      EXPECT_NE(why.find(p.message), std::string::npos) << why;
    }
  }
  // A lattice finer than 16 bits without the local flag is corrupt, at the flags.
  std::vector<uint8_t> bad = bytes;
  bad[geometry] = 20;
  bad[geometry + 17] = no_local;
  auto r = Decode(bad.data(), bad.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().ToString();
  EXPECT_NE(r.status().ToString().find("position bits 20 outside 1..16"), std::string::npos) << r.status().ToString();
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
  const size_t control_end = e->layer_prefix[e->stats.bspline.layer_bytes.size() - 1];  // 2 layers, or 1 merged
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
    ExpectValid(DecodeAndRecord(bad.data(), bad.size()));
    for (int layers = 3; layers <= 6; ++layers) {
      DecodeOptions d;
      d.layers = layers;
      ExpectValid(DecodeAndRecord(bad.data(), bad.size(), d));
    }
  }
}

// Damage aimed at each part of a bspline stream with every section kind:
// the patches section (labels, cut paths, loose vertices, a tg component),
// the control header and corners, the JPEG 2000 codestream (OpenJPEG and
// the parameterization then see hostile input) and the refine section.
// Flipped bits, runs of 0xFF and 0x00, and in-place truncation of the
// codestream: a Status or a well-formed mesh with finite positions.
TEST(Robustness, BsplineSectionsDamaged) {
  Mesh mesh = test::Concat({test::Icosphere(2), test::Disc(4, 10), test::Tetrahedron()});
  mesh.positions.insert(mesh.positions.end(), {5.0f, 5.0f, 5.0f});  // a loose vertex
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = 4;
  o.grid = 6;
  o.layers = 3;
  o.refine_step = 0.01;
  o.refine_splits = 1;
  auto e = Encode(mesh, o);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  ASSERT_GT(e->stats.bspline.tg_components, 0u);
  const std::vector<uint8_t>& bytes = e->bytes;
  // Section ranges (framing included), in stream order.
  std::vector<std::pair<std::string, std::pair<size_t, size_t>>> parts;
  size_t at = 0;
  for (const auto& sec : e->stats.sections) {
    parts.push_back({sec.name, {at, at + sec.bytes}});
    at += sec.bytes;
  }
  ASSERT_EQ(at, bytes.size());
  const size_t codestream = e->layer_prefix[0] - e->stats.bspline.layer_bytes[0];
  const size_t codestream_end = e->layer_prefix[e->stats.bspline.layer_bytes.size() - 1];
  std::pair<size_t, size_t> control{0, 0};
  for (auto& p : parts) {
    if (p.first == "control") control = p.second;
  }
  ASSERT_LT(control.first, codestream);
  parts.push_back({"control header and corners", {control.first, codestream}});
  parts.push_back({"codestream", {codestream, codestream_end}});
  std::mt19937 rng(4242);
  auto check = [&](const std::vector<uint8_t>& bad, const std::string& what) {
    SCOPED_TRACE(what);
    for (bool prefix : {false, true}) {
      DecodeOptions d;
      d.allow_prefix = prefix;
      d.layers = int(rng() % 6);
      auto r = DecodeAndRecord(bad.data(), bad.size(), d);
      ExpectValid(r);
      if (r.ok()) {
        for (float x : r->positions) ASSERT_TRUE(std::isfinite(x));
      }
    }
    (void)Inspect(bad.data(), bad.size(), InspectDepth::kStructure);
  };
  for (const auto& [name, range] : parts) {
    if (name == "header" || range.second <= range.first) continue;
    const size_t n = range.second - range.first;
    for (int trial = 0; trial < 60; ++trial) {
      std::vector<uint8_t> bad = bytes;
      const int flips = 1 + int(rng() % 4);
      for (int f = 0; f < flips; ++f) bad[range.first + rng() % n] ^= uint8_t(1u << (rng() % 8));
      check(bad, name + " flips");
    }
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<uint8_t> bad = bytes;
      const size_t start = range.first + rng() % n, len = 1 + rng() % std::min<size_t>(n, 16);
      const uint8_t fill = trial % 2 ? 0xFF : 0x00;
      for (size_t i = start; i < std::min(start + len, range.second); ++i) bad[i] = fill;
      check(bad, name + " run");
    }
  }
  // The codestream cut short in place (the layer table still says more).
  for (size_t cut = codestream; cut < codestream_end; cut += std::max<size_t>(1, (codestream_end - codestream) / 40)) {
    std::vector<uint8_t> bad(bytes.begin(), bytes.begin() + long(cut));
    check(bad, "codestream cut at " + std::to_string(cut));
  }
}

// Inputs the fuzzers found (tests/fuzz_regressions/README.md).
TEST(Robustness, FuzzRegressions) {
  const std::string dir = std::string(SPLINEMESH_SOURCE_DIR) + "/tests/fuzz_regressions";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".splm") continue;
    SCOPED_TRACE(entry.path().string());
    std::ifstream f(entry.path(), std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(bytes.empty());
    ++files;
    for (bool prefix : {false, true}) {
      DecodeOptions d;
      d.allow_prefix = prefix;
      d.layers = prefix ? int(bytes.size() % 19) : 0;
      ExpectValid(DecodeAndRecord(bytes.data(), bytes.size(), d));
    }
    (void)Inspect(bytes.data(), bytes.size(), InspectDepth::kStructure);
  }
  EXPECT_GE(files, 2);
}

// A stream that stores the JPEG 2000 main header (before 1.8; a 1.8
// encoder leaves SOC, SIZ and COD out and the decoder builds them from the
// image's shape) has its SIZ checked before OpenJPEG reads it: a hostile
// image size or tile grid is refused. The golden 1.1 stream stores it.
TEST(Robustness, JpegHeaderIsCheckedFirst) {
  std::ifstream f(test::SourceDir() + "/tests/golden/bspline_v1_1.splm", std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 6u);
  ASSERT_TRUE(Decode(bytes.data(), bytes.size()).ok());
  size_t cs = 0;
  for (size_t i = 6; i + 4 <= bytes.size() && cs == 0; ++i) {
    if (bytes[i] == 0xFF && bytes[i + 1] == 0x4F && bytes[i + 2] == 0xFF && bytes[i + 3] == 0x51) cs = i;
  }
  ASSERT_NE(cs, 0u) << "no SOC and SIZ in the 1.1 stream";
  auto put32 = [](std::vector<uint8_t>* b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) (*b)[at + size_t(i)] = uint8_t(v >> (24 - 8 * i));
  };
  const size_t siz = cs + 4;  // Lsiz at siz, Rsiz, then Xsiz at siz + 4
  std::vector<uint8_t> tall = bytes;
  put32(&tall, siz + 8, 1u << 20);  // Ysiz
  auto r = Decode(tall.data(), tall.size());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(r.status().message().find("wrong shape"), std::string::npos) << r.status().message();
  std::vector<uint8_t> tiles = bytes;
  put32(&tiles, siz + 20, 1);  // XTsiz
  put32(&tiles, siz + 24, 1);  // YTsiz
  r = Decode(tiles.data(), tiles.size());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(r.status().message().find("not one tile"), std::string::npos) << r.status().message();
}

// A 1.9 encoder's control codestream is bare (flags 3 of the control
// section): it leaves out SOC, SIZ, COD, QCD, SOT and SOD, so no marker
// stands where the codestream starts, and it decodes. The same section in a
// stream that says 1.8 is corrupt (1.8 knows flags 0 and 1 only).
TEST(Robustness, BareCodestreamHasNoHeader) {
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = 4;
  o.grid = 6;
  auto e = Encode(test::Icosphere(2), o);
  ASSERT_TRUE(e.ok()) << e.status().ToString();
  const size_t cs = e->layer_prefix[0] - e->stats.bspline.layer_bytes[0];
  const std::vector<uint8_t>& bytes = e->bytes;
  ASSERT_LT(cs + 2, bytes.size());
  EXPECT_FALSE(bytes[cs] == 0xFF && bytes[cs + 1] >= 0x90) << "the stored codestream starts with a marker";
  auto d = Decode(bytes.data(), bytes.size());
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->positions, e->layer_positions.back());
  std::vector<Section> sections;
  ASSERT_TRUE(ReadSections(bytes.data(), bytes.size(), &sections).ok());
  const Section* ks = FindSection(sections, kSectionControl);
  ASSERT_NE(ks, nullptr);
  ASSERT_EQ(ks->data[0], 3) << "a bare codestream";
  std::vector<uint8_t> older = bytes;
  older[5] = 8;
  auto r8 = Decode(older.data(), older.size());
  EXPECT_EQ(r8.status().code(), StatusCode::kCorrupt) << r8.status().ToString();
  // Hostile parameters (the control section's bytes 2 and 3: the
  // codestream's quality layers and levels, which also give QCD's length)
  // fail cleanly or decode.
  for (auto [layers, levels] : {std::pair<int, int>{1, 0}, {255, 4}, {4, 5}, {4, 9}, {4, 32}, {4, 33}, {0, 4}}) {
    std::vector<uint8_t> bad = bytes;
    bad[ks->offset + 2] = uint8_t(layers);
    bad[ks->offset + 3] = uint8_t(levels);
    auto r = Decode(bad.data(), bad.size());
    if (levels > 32 || layers == 0) {
      EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << layers << " " << levels;
    } else if (r.ok()) {
      for (uint32_t i : r->indices) ASSERT_LT(i, r->num_vertices());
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
    ExpectValid(DecodeAndRecord(bytes.data(), bytes.size()));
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
