// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Golden streams of bitstream version 1.0 (tests/golden/): the encoder must
// still write them byte for byte, and the decoder must still decode them to
// the same mesh (a digest of its positions and indices). Regenerate only on
// purpose: SPLINEMESH_UPDATE_GOLDEN=1 ctest -R Golden, and if the decoded
// digest changes, the stream version must change too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "bspline/control_section.h"
#include "bspline/j2k.h"
#include "container/stream_format.h"
#include "mesh_digest.h"
#include "splinemesh/splinemesh.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

struct Golden {
  const char* name;
  Mesh mesh;
  int bits;
};

// Every attribute kind and coding of stream 1.4 on a mesh with seams and
// several components (mode tg: the attributes decode bit for bit). The
// tangents are dP/du in the plane of the normal, as MikkTSpace's are, so
// that the tangent-from-normal prediction (1.4) codes them.
Mesh WithAttributes() {
  Mesh m = test::Concat({test::Icosphere(3), test::SplitSeams()});
  const uint32_t n = m.num_vertices();
  MeshAttribute normal{AttributeKind::kNormal, ComponentType::kFloat, false, 3, 10, {}};
  MeshAttribute tangent{AttributeKind::kTangent, ComponentType::kFloat, false, 4, 10, {}};
  MeshAttribute uv{AttributeKind::kTexcoord, ComponentType::kFloat, false, 2, 12, {}};
  MeshAttribute color{AttributeKind::kColor, ComponentType::kUint8, true, 4, 0, {}};
  MeshAttribute joints{AttributeKind::kJoints, ComponentType::kUint16, false, 4, 0, {}};
  MeshAttribute weights{AttributeKind::kWeights, ComponentType::kFloat, false, 4, 12, {}};
  MeshAttribute exact{AttributeKind::kGeneric, ComponentType::kFloat, false, 1, 0, {}};
  MeshAttribute shorts{AttributeKind::kGeneric, ComponentType::kInt16, true, 2, 0, {}};
  for (uint32_t v = 0; v < n; ++v) {
    const float* p = &m.positions[3 * size_t(v)];
    const double len = std::max(1e-6, std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]));
    double nn[3];
    for (int k = 0; k < 3; ++k) {
      nn[k] = double(float(p[k] / len));
      normal.values.push_back(nn[k]);
    }
    // The tangent is dP/du for u = 0.5 x + 0.5, v = 2 y + 0.5 z: along the
    // surface, orthogonal to the gradient of v, g = (0, 2, 0.5), so n x g,
    // pointing where u grows.
    double t[3] = {nn[1] * 0.5 - nn[2] * 2.0, -nn[0] * 0.5, nn[0] * 2.0};
    if (t[0] < 0) {
      for (double& x : t) x = -x;
    }
    const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (tl < 1e-3) {
      t[0] = 0;
      t[1] = 1;
      t[2] = 0;
    } else {
      for (double& x : t) x /= tl;
    }
    tangent.values.insert(tangent.values.end(), {double(float(t[0])), double(float(t[1])), double(float(t[2])),
                                                 p[2] > 0.6f ? -1.0 : 1.0});
    uv.values.insert(uv.values.end(), {double(float(0.5f * p[0] + 0.5f)), double(float(2.0f * p[1] + 0.5f * p[2]))});
    for (int k = 0; k < 4; ++k) color.values.push_back(double((v * 7 + 40 * k) % 256));
    for (int k = 0; k < 4; ++k) joints.values.push_back(double((v / 4 + k) % 20));
    const double w = 0.5 + 0.25 * double(v % 3);
    weights.values.insert(weights.values.end(), {w, (1 - w) * 0.5, (1 - w) * 0.25, (1 - w) * 0.25});
    exact.values.push_back(double(p[2] * 3.0f));
    shorts.values.insert(shorts.values.end(), {double(int(v) - 200), double(int(v) * 3 % 32767)});
  }
  m.attributes = {normal, uv, tangent, color, joints, weights, exact, shorts};
  return m;
}

std::vector<Golden> Goldens() {
  return {{"icosphere2_q12", test::Icosphere(2), 12},
          {"seams_q10", test::SplitSeams(), 10},
          {"genus2_q14", test::HolePlate(2, 3), 14},
          {"nonmanifold_q8", test::Concat({test::Bowtie(), test::FinEdge(4), test::WithDegenerateFaces()}), 8},
          {"attributes_q11", WithAttributes(), 11}};
}

// Mode bspline in a few small patches, every component on patches: the
// setting of the golden bspline streams.
EncodeOptions SmallBspline(int patches, int grid, int layers, uint32_t control_bytes) {
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = patches;
  o.grid = grid;
  o.tg_component_vertices = 0;
  o.layers = layers;
  o.control_bytes = control_bytes;
  return o;
}

using test::Digest;

std::string Path(const std::string& name, const char* ext) {
  return test::SourceDir() + "/tests/golden/" + name + ext;
}

// Writes golden stream `name` and the digest of its decode (regeneration).
void WriteGolden(const std::string& name, const std::vector<uint8_t>& bytes) {
  auto dec = Decode(bytes.data(), bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  std::ofstream(Path(name, ".splm"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  std::ofstream(Path(name, ".digest")) << std::hex << Digest(*dec) << "\n";
}

// The bytes of golden stream `name` (empty when it is missing).
std::vector<uint8_t> ReadGolden(const std::string& name) {
  std::ifstream f(Path(name, ".splm"), std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Version 1.0 streams, and (attributes_q11) a version 1.4 stream of mode tg
// with an attributes section.
TEST(Golden, StreamsOfVersion1_0) {
  const bool update = std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr;
  for (const Golden& g : Goldens()) {
    SCOPED_TRACE(g.name);
    EncodeOptions o;
    o.position_bits = g.bits;
    auto enc = Encode(g.mesh, o);
    ASSERT_TRUE(enc.ok());
    if (update) {
      auto dec = Decode(enc->bytes.data(), enc->bytes.size());
      ASSERT_TRUE(dec.ok());
      std::ofstream(Path(g.name, ".splm"), std::ios::binary)
          .write(reinterpret_cast<const char*>(enc->bytes.data()), std::streamsize(enc->bytes.size()));
      std::ofstream(Path(g.name, ".digest")) << std::hex << Digest(*dec) << "\n";
      continue;
    }
    std::vector<uint8_t> golden = ReadGolden(g.name);
    ASSERT_FALSE(golden.empty()) << "missing " << Path(g.name, ".splm");
    uint64_t digest = 0;
    std::ifstream(Path(g.name, ".digest")) >> std::hex >> digest;
    // Old files keep decoding to the same mesh.
    auto dec = Decode(golden.data(), golden.size());
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(Digest(*dec), digest) << "the decoder reads a version 1.0 stream differently";
    // The encoder is deterministic and unchanged.
    EXPECT_EQ(enc->bytes, golden) << "the encoder output changed; regenerate on purpose";
  }
}

// Version 1.6: mode tg on local frames, on meshes with boundaries, seams
// and a non-manifold part (so also the frames that fall back to the world
// axes). Integer-exact like 1.0: the encoder writes it byte for byte and
// the decoder decodes it to its digest.
TEST(Golden, LocalFramesOfVersion1_6) {
  const std::string name = "local_frames_v1_6";
  const Mesh mesh = test::Concat({test::Icosphere(3), test::HolePlate(2, 3), test::SplitSeams(), test::Bowtie()});
  EncodeOptions o;
  o.position_bits = 12;
  o.tangent_ratio = 1.5;
  auto enc = Encode(mesh, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_GT(enc->bytes.size(), 6u);
  EXPECT_EQ(enc->bytes[5], 6);
  if (std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr) {
    WriteGolden(name, enc->bytes);
    return;
  }
  std::vector<uint8_t> golden = ReadGolden(name);
  ASSERT_FALSE(golden.empty()) << "missing " << Path(name, ".splm");
  uint64_t digest = 0;
  std::ifstream(Path(name, ".digest")) >> std::hex >> digest;
  auto dec = Decode(golden.data(), golden.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(Digest(*dec), digest) << "the decoder reads a version 1.6 stream differently";
  EXPECT_EQ(enc->bytes, golden) << "the encoder output changed; regenerate on purpose";
}

// The attributes golden stream as the 1.3 encoder wrote it (a normal, a
// tangent before the texture coordinates, so without tangent prediction,
// and every other kind): it keeps decoding to the same mesh and attributes.
TEST(Golden, AttributesStreamOfVersion1_3) {
  std::vector<uint8_t> golden = ReadGolden("attributes_v1_3");
  ASSERT_FALSE(golden.empty()) << "missing " << Path("attributes_v1_3", ".splm");
  ASSERT_GT(golden.size(), 6u);
  EXPECT_EQ(golden[5], 3) << "a version 1.3 stream";
  uint64_t digest = 0;
  std::ifstream(Path("attributes_v1_3", ".digest")) >> std::hex >> digest;
  auto dec = Decode(golden.data(), golden.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->attributes.size(), 8u);
  EXPECT_EQ(Digest(*dec), digest) << "the decoder reads a version 1.3 attributes stream differently";
}

// The 1.4 golden stream uses the tangent-from-normal prediction; the same
// section in a stream that says 1.3 is corrupt.
TEST(Golden, TangentFromNormalNeedsVersion1_4) {
  std::vector<uint8_t> golden = ReadGolden("attributes_q11");
  ASSERT_FALSE(golden.empty()) << "missing " << Path("attributes_q11", ".splm");
  ASSERT_GT(golden.size(), 6u);
  EXPECT_EQ(golden[5], 4);
  auto info = Inspect(golden.data(), golden.size());
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  bool found = false;
  for (const AttributeStats& a : info->attributes) found |= a.predictor.find("tangent from normal") != std::string::npos;
  EXPECT_TRUE(found) << "the golden stream no longer covers predictor 5";
  std::vector<uint8_t> old = golden;
  old[5] = 3;
  auto dec = Decode(old.data(), old.size());
  ASSERT_FALSE(dec.ok());
  EXPECT_EQ(dec.status().code(), StatusCode::kCorrupt) << dec.status().ToString();
}

// A mode bspline stream of version 1.5 whose normals and texture
// coordinates are predicted from the surfaces and the patches' maps
// (predictors 6 and 7): it decodes to the same attributes. Those
// predictions read floating-point maps and surfaces, like the positions of
// mode bspline, so the digest is the reference decoder's on the reference
// toolchain (Debian's GCC, Eigen and
// OpenJPEG, as CI builds it); the encoder must also still write the stream.
TEST(Golden, SurfacePredictionsOfVersions1_5To1_9) {
  EncodeOptions o = SmallBspline(6, 8, 2, 500);
  o.attribute_predictors = {6, 7};
  auto enc = Encode(WithAttributes(), o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  struct Case {
    const char* name;
    int version;
    bool written;  // by today's encoder (1.5 streams no longer are: 1.8 codes the patch boundaries, 1.9 bare codestreams)
  };
  for (const Case& c : {Case{"attributes_bspline_v1_5", 5, false}, Case{"attributes_bspline_v1_8", 8, false},
                        Case{"attributes_bspline_v1_9", 9, true}}) {
    SCOPED_TRACE(c.name);
    if (std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr) {
      if (c.written) WriteGolden(c.name, enc->bytes);
      continue;
    }
    std::vector<uint8_t> golden = ReadGolden(c.name);
    ASSERT_FALSE(golden.empty()) << "missing " << Path(c.name, ".splm");
    ASSERT_GT(golden.size(), 6u);
    EXPECT_EQ(golden[5], c.version);
    auto info = Inspect(golden.data(), golden.size());
    ASSERT_TRUE(info.ok()) << info.status().ToString();
    int found = 0;
    for (const AttributeStats& a : info->attributes) {
      found += a.predictor.find("surface normal") != std::string::npos;
      found += a.predictor.find("from (u, v)") != std::string::npos;
    }
    EXPECT_EQ(found, 2) << "the golden stream no longer covers predictors 6 and 7";
    uint64_t digest = 0;
    std::ifstream(Path(c.name, ".digest")) >> std::hex >> digest;
    auto dec = Decode(golden.data(), golden.size());
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(dec->attributes.size(), 8u);
    EXPECT_EQ(Digest(*dec), digest) << "the decoder reads the surface predictions differently";
    if (c.written) {
      EXPECT_EQ(enc->bytes, golden) << "the encoder output changed; regenerate on purpose";
    } else if (c.version == 5) {
      // The surface predictions need 1.5: the same stream saying 1.4 is
      // corrupt (its patches section reads the same in 1.4 and 1.5).
      std::vector<uint8_t> old = golden;
      old[5] = 4;
      auto bad = Decode(old.data(), old.size());
      ASSERT_FALSE(bad.ok());
      EXPECT_EQ(bad.status().code(), StatusCode::kCorrupt) << bad.status().ToString();
    }
  }
}

// Mode bspline as the encoder writes it today without attributes, version
// 1.9 (bare codestreams) without and with refinement layers whose split
// layers predict in integers; and the same streams as earlier encoders
// wrote them, kept to check that they still decode: bspline_v1_1 and
// refined_v1_7 (patch labels per face), refined_v1_3 (before the integer
// splits), bspline_v1_8 and refined_v1_8 (compact codestreams). Like every mode bspline decode the digests are the reference
// decoder's on the reference toolchain; the refined ones end within half a
// step of the input.
TEST(Golden, BsplineStreamsOfVersions1_1To1_9) {
  const Mesh mesh = test::Concat({test::Icosphere(3), test::Torus(24, 12)});
  struct Case {
    const char* name;
    double refine_step;
    int version;
    bool written;  // by today's encoder
  };
  for (const Case& c : {Case{"bspline_v1_1", 0, 1, false}, Case{"refined_v1_3", 1.0 / 1023, 3, false},
                        Case{"refined_v1_7", 1.0 / 1023, 7, false}, Case{"bspline_v1_8", 0, 8, false},
                        Case{"refined_v1_8", 1.0 / 1023, 8, false}, Case{"bspline_v1_9", 0, 9, true},
                        Case{"refined_v1_9", 1.0 / 1023, 9, true}}) {
    SCOPED_TRACE(c.name);
    EncodeOptions o = SmallBspline(12, 10, 3, 300);
    o.refine_step = c.refine_step;
    o.refine_splits = c.refine_step > 0 ? 2 : 0;
    auto enc = Encode(mesh, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    ASSERT_GT(enc->bytes.size(), 6u);
    if (c.written) {
      EXPECT_EQ(enc->bytes[5], c.version);
    }
    if (std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr) {
      if (c.written) WriteGolden(c.name, enc->bytes);
      continue;
    }
    std::vector<uint8_t> golden = ReadGolden(c.name);
    ASSERT_FALSE(golden.empty()) << "missing " << Path(c.name, ".splm");
    ASSERT_EQ(golden[5], c.version);
    auto info = Inspect(golden.data(), golden.size());
    ASSERT_TRUE(info.ok()) << info.status().ToString();
    EXPECT_EQ(info->bspline.refine_layers, c.refine_step > 0 ? 3u : 0u);
    uint64_t digest = 0;
    std::ifstream(Path(c.name, ".digest")) >> std::hex >> digest;
    auto dec = Decode(golden.data(), golden.size());
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(Digest(*dec), digest) << "the decoder reads a version 1." << c.version << " bspline stream differently";
    if (c.written) {
      EXPECT_EQ(enc->bytes, golden) << "the encoder output changed; regenerate on purpose";
    }
    if (c.refine_step > 0) {
      // Exact refinement: every coordinate within half a step of the input
      // (the stream's vertex order is the encoder's).
      ASSERT_EQ(enc->vertex_map.size(), dec->num_vertices());
      double worst = 0;
      for (uint32_t v = 0; v < dec->num_vertices(); ++v) {
        for (int k = 0; k < 3; ++k) {
          worst = std::max(worst, double(std::abs(dec->positions[3 * size_t(v) + k] -
                                                  mesh.positions[3 * size_t(enc->vertex_map[v]) + k])));
        }
      }
      EXPECT_LE(worst, 0.5 * c.refine_step + 1e-6);
    }
  }
  if (std::getenv("SPLINEMESH_UPDATE_GOLDEN") != nullptr) return;
  // 1.8 and 1.9 code the same patches as 1.1 and 1.7 did (their control
  // images differ: the encoder no longer spends OpenJPEG's comment bytes,
  // nor, from 1.8, its main header's).
  for (const auto& [older, newer] : {std::pair<const char*, const char*>{"bspline_v1_1", "bspline_v1_8"},
                                     {"refined_v1_7", "refined_v1_8"},
                                     {"attributes_bspline_v1_5", "attributes_bspline_v1_8"},
                                     {"bspline_v1_8", "bspline_v1_9"},
                                     {"refined_v1_8", "refined_v1_9"},
                                     {"attributes_bspline_v1_8", "attributes_bspline_v1_9"}}) {
    const std::vector<uint8_t> a = ReadGolden(older), b = ReadGolden(newer);
    auto ia = Inspect(a.data(), a.size(), InspectDepth::kStructure);
    auto ib = Inspect(b.data(), b.size(), InspectDepth::kStructure);
    ASSERT_TRUE(ia.ok() && ib.ok());
    ASSERT_GT(ia->bspline.patch_faces.size(), 1u) << older;
    EXPECT_EQ(ia->bspline.patches, ib->bspline.patches) << older;
    EXPECT_EQ(ia->bspline.patch_faces, ib->bspline.patch_faces) << older;
    EXPECT_EQ(ia->bspline.patch_boundary, ib->bspline.patch_boundary) << older;
    EXPECT_EQ(ia->bspline.cut_paths, ib->bspline.cut_paths) << older;
    EXPECT_EQ(ia->bspline.cut_edges, ib->bspline.cut_edges) << older;
  }
  // The 1.7 integer split predictors need 1.7: the 1.7 stream saying 1.6
  // (whose patches section reads the same) is corrupt.
  std::vector<uint8_t> old = ReadGolden("refined_v1_7");
  ASSERT_GT(old.size(), 6u);
  old[5] = 6;
  auto r = Decode(old.data(), old.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().ToString();
  EXPECT_NE(r.status().message().find("split predictor"), std::string::npos) << r.status().ToString();
}

// A bare codestream is the compact one without the bytes J2kBareHeader
// rebuilds: the 1.8 golden streams, their control codestreams cut by those
// bytes (checked to be exactly J2kQuantization's QCD, then SOT and SOD),
// flags 3, layer ends 45 bytes lower and version 1.9, decode to their 1.8
// digests (the spec's QCD rule and the 1.8 codestream agree).
TEST(Golden, BareCodestreamIsTheCompactOneCut) {
  for (const char* name : {"bspline_v1_8", "refined_v1_8", "attributes_bspline_v1_8"}) {
    SCOPED_TRACE(name);
    const std::vector<uint8_t> golden = ReadGolden(name);
    ASSERT_FALSE(golden.empty()) << "missing " << Path(name, ".splm");
    std::vector<Section> sections;
    ASSERT_TRUE(ReadSections(golden.data(), golden.size(), &sections).ok());
    ByteWriter same, bare;
    same.PutBytes(golden.data(), 6);
    bare.PutBytes(golden.data(), 6);
    std::vector<uint8_t> bare_bytes;
    for (const Section& sec : sections) {
      std::vector<uint8_t> payload(sec.data, sec.data + sec.size);
      WriteSection(&same, sec.id, payload);
      if (sec.id == kSectionControl) {
        ByteReader r(sec.data, sec.size, "control");
        ControlHeader h;
        ASSERT_TRUE(h.Read(&r, 8).ok());
        ASSERT_TRUE(h.compact && !h.bare);
        const size_t cs = sec.size - r.remaining();
        std::vector<uint8_t> cut = J2kQuantization(16, h.levels);
        const uint8_t tile_part[14] = {0xFF, 0x90, 0, 10, 0, 0, 0, 0, 0, 0, 0, 1, 0xFF, 0x93};
        cut.insert(cut.end(), tile_part, tile_part + 14);
        ASSERT_GE(r.remaining(), cut.size());
        ASSERT_TRUE(std::equal(cut.begin(), cut.end(), sec.data + cs)) << "not the QCD, SOT and SOD of the spec";
        h.bare = true;
        for (uint32_t& e : h.layer_end) e -= uint32_t(cut.size());
        ByteWriter w;
        h.Write(&w);
        w.PutBytes(sec.data + cs + cut.size(), r.remaining() - cut.size());
        payload = w.Take();
      }
      WriteSection(&bare, sec.id, payload);
    }
    ASSERT_EQ(same.bytes(), golden) << "the sections rebuilt as they were";
    std::vector<uint8_t> b = bare.Take();
    // 45 bytes fewer, and a byte or two of varints (the layer ends, the
    // section's length) where they fall below a power of 128.
    EXPECT_LE(b.size(), golden.size() - 45);
    EXPECT_GE(b.size(), golden.size() - 45 - 4);
    b[5] = 9;
    uint64_t digest = 0;
    std::ifstream(Path(name, ".digest")) >> std::hex >> digest;
    auto dec = Decode(b.data(), b.size());
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(Digest(*dec), digest);
  }
}

// Damaged patches sections of mode bspline, coded face by face (1.1, 1.7)
// and as boundaries (1.8): each fails cleanly or decodes to a valid mesh
// (CI runs this under ASan and UBSan).
TEST(Golden, DamagedPatchesSections) {
  for (const char* name : {"bspline_v1_1", "refined_v1_7", "bspline_v1_8", "refined_v1_8"}) {
    SCOPED_TRACE(name);
    const std::vector<uint8_t> golden = ReadGolden(name);
    ASSERT_FALSE(golden.empty()) << "missing " << Path(name, ".splm");
    std::vector<Section> sections;
    ASSERT_TRUE(ReadSections(golden.data(), golden.size(), &sections).ok());
    const Section* ps = FindSection(sections, kSectionPatches);
    ASSERT_NE(ps, nullptr);
    ASSERT_GT(ps->size, 8u);
    std::mt19937 rng(13);
    int failed = 0;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<uint8_t> bad = golden;
      for (int f = 0; f < 2; ++f) bad[ps->offset + rng() % ps->size] ^= uint8_t(1u << (rng() % 8));
      auto r = Decode(bad.data(), bad.size());
      if (!r.ok()) {
        ++failed;
        continue;
      }
      for (uint32_t i : r->indices) ASSERT_LT(i, r->num_vertices());
    }
    EXPECT_GT(failed, 100) << "most damage to a patches section is caught";
  }
}

// A refined mode bspline stream of version 1.2 (written by the encoder of
// that version, whose refinement layers were in each vertex's normal frame):
// it keeps decoding to the same mesh. Decoding mode bspline is not bit-exact
// across implementations, so the digest is the reference decoder's on the
// reference toolchain (Debian's GCC and OpenJPEG, as CI builds it).
TEST(Golden, RefinedStreamOfVersion1_2) {
  const std::string name = "refined_v1_2";
  if (std::getenv("SPLINEMESH_UPDATE_GOLDEN_1_2") != nullptr) {
    // Only with the 1.2 encoder (before 1.3); kept to show how it was made.
    const Mesh mesh = test::Concat({test::Icosphere(3), test::Torus(24, 12)});
    EncodeOptions o = SmallBspline(12, 10, 3, 300);
    o.refine_step = 1.0 / 1023;
    o.refine_splits = 2;
    o.refine_sparse = 0.02;
    auto enc = Encode(mesh, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    ASSERT_EQ(enc->bytes[5], 2);
    auto dec = Decode(enc->bytes.data(), enc->bytes.size());
    ASSERT_TRUE(dec.ok());
    std::ofstream(Path(name, ".splm"), std::ios::binary)
        .write(reinterpret_cast<const char*>(enc->bytes.data()), std::streamsize(enc->bytes.size()));
    std::ofstream(Path(name, ".digest")) << std::hex << Digest(*dec) << "\n";
    std::ofstream(Path(name, ".positions"), std::ios::binary)
        .write(reinterpret_cast<const char*>(dec->positions.data()), std::streamsize(dec->positions.size() * 4));
    return;
  }
  std::vector<uint8_t> golden = ReadGolden(name);
  ASSERT_FALSE(golden.empty()) << "missing " << Path(name, ".splm");
  ASSERT_GT(golden.size(), 6u);
  EXPECT_EQ(golden[5], 2) << "a version 1.2 stream";
  uint64_t digest = 0;
  std::ifstream(Path(name, ".digest")) >> std::hex >> digest;
  auto dec = Decode(golden.data(), golden.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  if (std::getenv("SPLINEMESH_UPDATE_GOLDEN_1_2_POSITIONS") != nullptr) {
    ASSERT_EQ(Digest(*dec), digest) << "only from a decode that matches the digest";
    std::ofstream(Path(name, ".positions"), std::ios::binary)
        .write(reinterpret_cast<const char*>(dec->positions.data()), std::streamsize(dec->positions.size() * 4));
    return;
  }
  // The reference decoder's positions: exactly on the reference toolchain
  // (the digest), and within 1e-4 of the diagonal elsewhere (mode bspline
  // is not bit-exact across implementations, and 1.2 refinement amplifies
  // differences of the base).
  std::ifstream pf(Path(name, ".positions"), std::ios::binary);
  std::vector<float> reference(dec->positions.size());
  pf.read(reinterpret_cast<char*>(reference.data()), std::streamsize(reference.size() * 4));
  ASSERT_TRUE(pf) << "missing or short " << Path(name, ".positions");
  Mesh ref_mesh;
  ref_mesh.positions = reference;
  double worst = 0;
  for (size_t i = 0; i < reference.size(); ++i) worst = std::max(worst, double(std::abs(reference[i] - dec->positions[i])));
  EXPECT_LE(worst, 1e-4 * test::Diagonal(ref_mesh)) << "the decoder reads a version 1.2 refined stream differently";
  Mesh same = *dec;
  same.positions = reference;
  EXPECT_EQ(Digest(same), digest) << "the connectivity and attributes of the 1.2 stream changed";
  if (Digest(*dec) != digest) std::printf("1.2 positions differ from the reference toolchain's by %.3g\n", worst);
}

// Damaged refine sections of the 1.2 golden stream (the 1.2 reading, which
// the encoder no longer exercises) and of the 1.7 one (integer split
// layers) fail cleanly or decode to valid meshes (CI runs this under ASan
// and UBSan).
TEST(Golden, DamagedRefinedStreams) {
  for (const char* name : {"refined_v1_2", "refined_v1_7"}) {
    SCOPED_TRACE(name);
    std::vector<uint8_t> golden = ReadGolden(name);
    ASSERT_FALSE(golden.empty()) << "missing " << Path(name, ".splm");
    auto info = Inspect(golden.data(), golden.size());
    ASSERT_TRUE(info.ok());
    EXPECT_GE(info->bspline.refine_layers, 3u);
    const size_t refine_start = info->bspline.layer_prefix[info->bspline.layer_bytes.size() - 1];
    std::mt19937 rng(12);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<uint8_t> bad = golden;
      for (int f = 0; f < 2; ++f) bad[refine_start + rng() % (bad.size() - refine_start)] ^= uint8_t(1u << (rng() % 8));
      auto r = Decode(bad.data(), bad.size());
      if (r.ok()) {
        for (uint32_t i : r->indices) ASSERT_LT(i, r->num_vertices());
      }
    }
  }
}

// DecodeOptions::timings: each stage of the stream's mode is timed, the
// others stay 0, the laps add up to no more than the total, and the mesh is
// the one decoded without it.
TEST(Golden, DecodeTimingsChangeNothing) {
  for (const char* name : {"icosphere2_q12", "refined_v1_2", "attributes_v1_3"}) {
    SCOPED_TRACE(name);
    const std::vector<uint8_t> bytes = ReadGolden(name);
    ASSERT_FALSE(bytes.empty()) << "missing " << Path(name, ".splm");
    auto plain = Decode(bytes.data(), bytes.size());
    ASSERT_TRUE(plain.ok()) << plain.status().ToString();
    DecodeTimings t;
    t.geometry_tg = t.parameterize = -1;  // overwritten
    DecodeOptions o;
    o.timings = &t;
    auto timed = Decode(bytes.data(), bytes.size(), o);
    ASSERT_TRUE(timed.ok()) << timed.status().ToString();
    EXPECT_EQ(Digest(*timed), Digest(*plain));
    const double laps[] = {t.sections, t.connectivity, t.geometry_tg, t.patches, t.parameterize,
                           t.image,    t.surfaces,     t.refine,      t.attributes};
    double sum = 0;
    for (double x : laps) {
      EXPECT_GE(x, 0);
      sum += x;
    }
    EXPECT_LE(sum, t.total * (1 + 1e-9) + 1e-6);
    EXPECT_GT(t.connectivity, 0);
    const bool bspline = std::string(name) == "refined_v1_2";
    if (bspline) {
      EXPECT_EQ(t.geometry_tg, 0);
      EXPECT_GT(t.parameterize, 0);
      EXPECT_GT(t.image, 0);
      EXPECT_GT(t.refine, 0);
    } else {
      EXPECT_GT(t.geometry_tg, 0);
      EXPECT_EQ(t.parameterize + t.image + t.surfaces + t.refine + t.patches, 0);
    }
  }
}

// DecodeCache: every layer prefix and layer count of the bspline golden
// streams (one with refinement layers, one with surface-predicted
// attributes), decoded with one cache, in an order that revisits streams,
// gives the mesh (or the status) of a decode without it, and the cache is
// hit once a stream's state is kept; so does a damaged copy (other bytes
// before the control section).
TEST(Golden, DecodeCacheChangesNothing) {
  DecodeCache cache(2);
  uint64_t decodes = 0;
  for (int round = 0; round < 2; ++round) {
    for (const char* name : {"refined_v1_2", "attributes_bspline_v1_5"}) {
      SCOPED_TRACE(name);
      const std::vector<uint8_t> bytes = ReadGolden(name);
      ASSERT_FALSE(bytes.empty()) << "missing " << Path(name, ".splm");
      auto info = Inspect(bytes.data(), bytes.size());
      ASSERT_TRUE(info.ok()) << info.status().ToString();
      std::vector<size_t> ends(info->bspline.layer_prefix.begin(), info->bspline.layer_prefix.end());
      ASSERT_GE(ends.size(), 2u);
      for (size_t k = 0; k <= ends.size(); ++k) {
        for (int layers : {0, int(k)}) {
          DecodeOptions plain_options;
          plain_options.allow_prefix = k < ends.size();
          plain_options.layers = layers;
          const size_t n = k < ends.size() ? ends[k] : bytes.size();
          auto plain = Decode(bytes.data(), n, plain_options);
          DecodeOptions cached_options = plain_options;
          cached_options.cache = &cache;
          auto cached = Decode(bytes.data(), n, cached_options);
          ++decodes;
          ASSERT_EQ(plain.ok(), cached.ok()) << k << " " << layers;
          if (!plain.ok()) {
            EXPECT_EQ(plain.status().code(), cached.status().code());
            continue;
          }
          EXPECT_EQ(Digest(*plain), Digest(*cached)) << "prefix " << k << ", " << layers << " layers";
        }
      }
      // The header's vertex count changed: not the same stream.
      std::vector<uint8_t> other = bytes;
      other[8] ^= 1;
      DecodeOptions o;
      o.cache = &cache;
      auto a = Decode(other.data(), other.size());
      auto b = Decode(other.data(), other.size(), o);
      ++decodes;
      ASSERT_EQ(a.ok(), b.ok());
      if (a.ok()) {
        EXPECT_EQ(Digest(*a), Digest(*b));
      } else {
        EXPECT_EQ(a.status().code(), b.status().code());
      }
    }
  }
  // Every decode of the two streams but the first of each was a hit.
  EXPECT_LE(cache.hits() + cache.misses(), decodes);
  EXPECT_GE(cache.hits(), decodes / 2);
}

}  // namespace
}  // namespace splinemesh
