// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Refinement layers (mode bspline, stream 1.3): every layer prefix decodes
// to what the encoder predicted with the full connectivity and no cracks,
// the error never rises from one refinement layer to the next, the bounds
// the layers promise hold at every vertex, the encoder is deterministic
// (also through a session's cached control layers), versions are written
// and checked, and damaged refine sections never crash the decoder.
#include <gtest/gtest.h>

#include <array>
#include <cfloat>
#include <cmath>
#include <map>
#include <cstdio>
#include <random>
#include <string>

#include "scale.h"
#include "mesh_io.h"
#include "splinemesh/splinemesh.h"
#include "container/byte_io.h"
#include "container/stream_format.h"
#include "refine/refine.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

EncodeOptions Refined(const Mesh& m, int qp, int splits, double sparse_fraction) {
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = 12;
  o.grid = 10;
  o.tg_component_vertices = 0;  // every component gets patches
  o.layers = 3;
  o.control_bytes = 300;
  const MeshScale s = ScaleOf(m);
  o.refine_step = qp > 0 ? s.side / double((1 << qp) - 1) : 0;
  o.refine_splits = splits;
  o.refine_sparse = sparse_fraction * s.diagonal;
  return o;
}


void ExpectNoCracks(const Mesh& in, const std::vector<float>& pos, const std::vector<uint32_t>& map) {
  EXPECT_EQ(test::CrackedVertex(in, pos, map), "");
}

class RefineGenerated : public ::testing::TestWithParam<std::pair<std::string, Mesh>> {};

// Control layers, a sparse layer, a cells layer and two split layers: each
// prefix (by layer count and by bytes) gives the encoder's positions, the
// input's connectivity, no cracks; the largest vertex error never rises
// (the encoder merges control layers for it), the RMS error never rises over
// the refinement layers, and the last one meets its bound at every vertex.
TEST_P(RefineGenerated, EveryLayerPrefixDecodesAndErrorFalls) {
  const Mesh& input = GetParam().second;
  const EncodeOptions o = Refined(input, 10, 2, 0.01);
  auto enc = Encode(input, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  const uint32_t refine = enc->stats.bspline.refine_layers;
  ASSERT_EQ(refine, 4u);  // sparse, cells, two splits
  const size_t control = enc->stats.bspline.layer_bytes.size();
  ASSERT_EQ(control + enc->stats.bspline.merged_layers, 3u);
  ASSERT_EQ(enc->layer_prefix.size(), control + refine);
  ASSERT_EQ(enc->layer_positions.size(), enc->layer_prefix.size());
  EXPECT_EQ(enc->layer_prefix.back(), enc->bytes.size());
  EXPECT_EQ(enc->bytes[5], kStreamVersionMinor) << "mode bspline streams are version 1.9";
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(test::CompareConnectivity(input, *dec, enc->vertex_map, enc->face_map), "");
  EXPECT_EQ(dec->positions, enc->layer_positions.back());
  auto stats = Inspect(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->bspline.layer_prefix, enc->layer_prefix);
  EXPECT_EQ(stats->bspline.refine_layers, refine);

  double prev_max = 1e300, prev_rms = 1e300;
  for (size_t k = 0; k < enc->layer_prefix.size(); ++k) {
    SCOPED_TRACE("layer " + std::to_string(k + 1));
    DecodeOptions by_count;
    by_count.layers = int(k + 1);
    auto a = Decode(enc->bytes.data(), enc->bytes.size(), by_count);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    EXPECT_EQ(a->positions, enc->layer_positions[k]);
    EXPECT_EQ(a->indices, dec->indices);
    DecodeOptions prefix;
    prefix.allow_prefix = true;
    auto b = Decode(enc->bytes.data(), enc->layer_prefix[k], prefix);
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    EXPECT_EQ(b->positions, enc->layer_positions[k]);
    // One byte short of the next layer decodes this one.
    if (k + 1 < enc->layer_prefix.size()) {
      auto c = Decode(enc->bytes.data(), enc->layer_prefix[k + 1] - 1, prefix);
      ASSERT_TRUE(c.ok()) << c.status().ToString();
      EXPECT_EQ(c->positions, enc->layer_positions[k]);
      // A prefix is not a stream, except the one that ends with the control
      // section: a whole stream without its (optional) refine section.
      EXPECT_EQ(Decode(enc->bytes.data(), enc->layer_prefix[k]).ok(), k + 1 == control);
    }
    ExpectNoCracks(input, enc->layer_positions[k], enc->vertex_map);
    const double mx = MaxVertexError(input, enc->layer_positions[k], enc->vertex_map);
    const double rms = RmsVertexError(input, enc->layer_positions[k], enc->vertex_map);
    EXPECT_LE(mx, prev_max * (1 + 1e-9));
    if (k >= control) {  // refinement layers
      EXPECT_LE(rms, prev_rms * (1 + 1e-9));
    }
    if (k == control) {  // the sparse layer leaves no vertex farther than its threshold
      EXPECT_LE(mx, o.refine_sparse * (1 + 1e-6));
    }
    prev_max = mx;
    prev_rms = rms;
  }
  // Cells of step * 2^2, split twice: every vertex within half the
  // diagonal of a cube of side refine_step (plus binary32 rounding).
  EXPECT_LE(prev_max, std::sqrt(3.0) / 2 * o.refine_step * (1 + 1e-4) + 1e-6 * ScaleOf(input).side);
}

TEST_P(RefineGenerated, DeterministicAndSessionLikeFresh) {
  const Mesh& input = GetParam().second;
  const EncodeOptions o = Refined(input, 12, 1, 0);
  auto a = Encode(input, o);
  auto b = Encode(input, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->bytes, b->bytes);
  // Through a session: the control layers come from its cache after the
  // first encode at this control size; the stream must not change.
  auto session = EncoderSession::Create(input, o);
  ASSERT_TRUE(session.ok());
  EncodeOptions plain = o;
  plain.refine_step = 0;
  auto p = (*session)->Encode(plain);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->stats.bspline.refine_layers, 0u);
  EXPECT_EQ(p->bytes[5], 9) << "bspline without refinement is version 1.9 too";
  auto s = (*session)->Encode(o);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->bytes, a->bytes);
  EXPECT_EQ(s->layer_positions, a->layer_positions);
  auto again = (*session)->Encode(plain);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->bytes, p->bytes);
}

std::vector<std::pair<std::string, Mesh>> RefineMeshes() {
  return {{"icosphere", test::Icosphere(3)},
          {"torus", test::Torus(40, 20)},
          {"hole_plate", test::HolePlate(3)},
          {"seams", test::SplitSeams()},
          {"components", test::Concat({test::Icosphere(2), test::Disc(4, 10), test::Tetrahedron()})},
          {"nonmanifold", test::Concat({test::Bowtie(), test::FinEdge(3), test::Icosphere(2)})},
          {"isolated", test::WithIsolatedVertices()}};
}

INSTANTIATE_TEST_SUITE_P(Generated, RefineGenerated, ::testing::ValuesIn(RefineMeshes()),
                         [](const auto& info) { return info.param.first; });

// The near-lossless bound: cells of the step of N-bit quantization without
// splits keep every vertex within the error of N-bit quantization (half a
// cell's diagonal), as mode tg does.
TEST(Refine, NearLosslessBoundHoldsAtEveryVertex) {
  const Mesh mesh = test::Concat({test::Torus(60, 30), test::Icosphere(3)});
  const MeshScale s = ScaleOf(mesh);
  for (int qp : {8, 12, 16}) {
    SCOPED_TRACE("qp " + std::to_string(qp));
    auto enc = Encode(mesh, Refined(mesh, qp, 0, 0));
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    auto dec = Decode(enc->bytes.data(), enc->bytes.size());
    ASSERT_TRUE(dec.ok());
    const double bound = std::sqrt(3.0) / 2 * s.side / double((1 << qp) - 1);
    EXPECT_LE(MaxVertexError(mesh, dec->positions, enc->vertex_map), bound * (1 + 1e-3));
    EncodeOptions tg;
    tg.position_bits = qp;
    auto t = Encode(mesh, tg);
    ASSERT_TRUE(t.ok());
    auto td = Decode(t->bytes.data(), t->bytes.size());
    ASSERT_TRUE(td.ok());
    EXPECT_LE(MaxVertexError(mesh, td->positions, t->vertex_map), bound * (1 + 1e-3)) << "the same bound as tg";
  }
}

// Stream 1.3 refines in world axes: after the cells layer and after every
// split layer, each coordinate of every refined vertex is within half that
// layer's step of the input's (the lattice and the cells are axis-aligned).
TEST(Refine, EveryCoordinateWithinHalfTheStep) {
  const Mesh mesh = test::Concat({test::Icosphere(4), test::Torus(30, 12)});
  for (int splits : {0, 2}) {
    SCOPED_TRACE("splits " + std::to_string(splits));
    const EncodeOptions o = Refined(mesh, 10, splits, 0);
    auto enc = Encode(mesh, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    ASSERT_EQ(enc->stats.bspline.refine_layers, uint32_t(1 + splits));
    const size_t control = enc->layer_positions.size() - size_t(1 + splits);
    for (int j = 0; j <= splits; ++j) {
      const std::vector<float>& p = enc->layer_positions[control + size_t(j)];
      const double half = 0.5 * std::ldexp(o.refine_step, splits - j);
      double worst = 0;
      for (uint32_t d = 0; d < enc->vertex_map.size(); ++d) {
        const uint32_t v = enc->vertex_map[d];
        for (int c = 0; c < 3; ++c) {
          worst = std::max(worst, std::abs(double(p[3 * size_t(d) + c]) - double(mesh.positions[3 * size_t(v) + c])));
        }
      }
      EXPECT_LE(worst, half + 1e-6) << "layer " << j;  // binary32 output: a few ulps of coordinates near 1
    }
  }
}

TEST(Refine, BadOptionsAreErrors) {
  const Mesh mesh = test::Icosphere(2);
  EncodeOptions o = Refined(mesh, 10, 2, 0);
  o.refine_splits = 9;
  EXPECT_EQ(Encode(mesh, o).status().code(), StatusCode::kInvalidArgument);
  o = Refined(mesh, 10, 2, 0);
  o.control_bytes = 0;
  o.target_bpv = 8;  // a stream target does not say how to split it
  EXPECT_EQ(Encode(mesh, o).status().code(), StatusCode::kInvalidArgument);
}

// Split layers whose children are predicted in integers (stream 1.7, the
// encoder's choice on a sphere): the refine section names predictor 8 or 9,
// the stream decodes to the encoder's positions, and the same section read
// as a version 1.6 one is corrupt. (Since 1.8 every mode bspline stream
// says 1.8 or later, so the section is read on its own here;
// Golden.DamagedRefinedStreams and Golden.BsplineStreamsOfVersions1_1To1_9
// keep the 1.7 stream.)
TEST(Refine, IntegerSplitLayersNeedVersion1_7) {
  const Mesh mesh = test::Icosphere(4);
  auto enc = Encode(mesh, Refined(mesh, 12, 2, 0));
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_GT(enc->bytes.size(), 6u);
  ASSERT_EQ(enc->bytes[5], 9);
  std::vector<Section> sections;
  ASSERT_TRUE(ReadSections(enc->bytes.data(), enc->bytes.size(), &sections).ok());
  const Section* rs = FindSection(sections, kSectionRefine);
  ASSERT_NE(rs, nullptr);
  RefineHeader h;
  ByteReader r8(rs->data, rs->size, "refine");
  ASSERT_TRUE(ReadRefineHeader(&r8, 8, &h).ok());
  bool integer = false;
  for (const RefineLayer& L : h.layers) integer |= L.predictor == kSplitLattice || L.predictor == kSplitLatticeAll;
  ASSERT_TRUE(integer) << "the encoder no longer picks an integer split predictor on a sphere";
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->positions, enc->layer_positions.back());
  ByteReader r6(rs->data, rs->size, "refine");
  const Status old = ReadRefineHeader(&r6, 6, &h);
  ASSERT_FALSE(old.ok());
  EXPECT_EQ(old.code(), StatusCode::kCorrupt) << old.ToString();
  EXPECT_NE(old.message().find("split predictor"), std::string::npos) << old.ToString();
}

// A version 1.1 stream may not carry a refine section, and bytes after the
// control section of a 1.1 stream are still trailing data.
TEST(Refine, VersionsAreChecked) {
  const Mesh mesh = test::Icosphere(2);
  auto enc = Encode(mesh, Refined(mesh, 10, 1, 0));
  ASSERT_TRUE(enc.ok());
  std::vector<uint8_t> old = enc->bytes;
  old[5] = 1;
  auto r = Decode(old.data(), old.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << r.status().ToString();
  std::vector<uint8_t> newer = enc->bytes;
  newer[5] = kStreamVersionMinor + 1;
  EXPECT_EQ(Decode(newer.data(), newer.size()).status().code(), StatusCode::kUnsupportedVersion);
  EncodeOptions plain = Refined(mesh, 10, 1, 0);
  plain.refine_step = 0;
  auto p = Encode(mesh, plain);
  ASSERT_TRUE(p.ok());
  std::vector<uint8_t> trailing = p->bytes;
  trailing.push_back(0x01);
  EXPECT_EQ(Decode(trailing.data(), trailing.size()).status().code(), StatusCode::kTrailingData);
  trailing.back() = 0x07;  // the start of a refine section, cut short
  EXPECT_EQ(Decode(trailing.data(), trailing.size()).status().code(), StatusCode::kTruncated);
  DecodeOptions prefix;
  prefix.allow_prefix = true;
  auto cut = Decode(trailing.data(), trailing.size(), prefix);
  ASSERT_TRUE(cut.ok()) << cut.status().ToString();
  EXPECT_EQ(cut->positions, p->layer_positions.back());
}

TEST(Refine, DamagedRefineSectionsNeverCrash) {
  const Mesh mesh = test::Concat({test::Icosphere(2), test::Disc(4, 10)});
  auto enc = Encode(mesh, Refined(mesh, 10, 2, 0.01));
  ASSERT_TRUE(enc.ok());
  const std::vector<uint8_t>& bytes = enc->bytes;
  const size_t refine_start = enc->layer_prefix[enc->stats.bspline.layer_bytes.size() - 1];  // the end of the control layers
  for (size_t n = refine_start + 1; n < bytes.size(); ++n) {
    EXPECT_FALSE(Decode(bytes.data(), n).ok());
    DecodeOptions p;
    p.allow_prefix = true;
    auto r = Decode(bytes.data(), n, p);
    ASSERT_TRUE(r.ok()) << n << ": " << r.status().ToString();  // at least the control layers
  }
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bad = bytes;
    for (int f = 0; f < 2; ++f) {
      bad[refine_start + rng() % (bad.size() - refine_start)] ^= uint8_t(1u << (rng() % 8));
    }
    auto r = Decode(bad.data(), bad.size());
    if (r.ok()) {
      for (uint32_t i : r->indices) ASSERT_LT(i, r->num_vertices());
      for (float x : r->positions) ASSERT_TRUE(std::isfinite(x));
    }
  }
}

// Decoders that agree on the integers agree on the positions (spec,
// "Numerical accuracy"): with the base moved by up to 1e-6 of the diagonal
// per coordinate, as another decoder's may be, every refined coordinate
// moves by no more than the base did, plus the cells layer's step when split
// layers follow (a split decision may go the other way, but only within the
// cell). On generated meshes and the shared ones, with and without sparse
// and split layers.
TEST(Refine, PerturbedBaseStaysWithinTheBound) {
  constexpr double kPerturbation = 1e-6;
  struct Case {
    std::string name;
    Mesh mesh;
    EncodeOptions o;
  };
  std::vector<Case> cases;
  for (auto& [name, mesh] : RefineMeshes()) {
    cases.push_back({name + " qp 10", mesh, Refined(mesh, 10, 0, 0)});
    cases.push_back({name + " qp 14, sparse, 2 splits", mesh, Refined(mesh, 14, 2, 0.01)});
  }
  for (const std::string& path : test::SharedMeshes()) {
    auto data = ReadMeshFile(path);
    if (!data.ok() || data->positions.size() / 3 > 60000) continue;
    Mesh m;
    m.positions = data->positions;
    m.indices = data->indices;
    for (int qp : {11, 14}) {
      EncodeOptions o = Refined(m, qp, qp == 14 ? 2 : 0, qp == 14 ? 0.002 : 0);
      o.patches = 50;
      o.grid = 24;
      o.control_bytes = uint32_t(m.num_vertices() / 4);  // about 2 bits per vertex of control layers
      cases.push_back({path + " qp " + std::to_string(qp), m, o});
    }
  }
  double worst_plain = 0, worst_split = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto enc = Encode(c.mesh, c.o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    ASSERT_GT(enc->stats.bspline.refine_layers, 0u);
    auto a = Decode(enc->bytes.data(), enc->bytes.size());
    DecodeOptions moved;
    moved.base_perturbation = kPerturbation;
    auto b = Decode(enc->bytes.data(), enc->bytes.size(), moved);
    ASSERT_TRUE(a.ok() && b.ok());
    // The perturbation is of the base's diagonal; the bound's D is the
    // reference's decoded diagonal (they differ by the refinement).
    Mesh base;
    base.positions = enc->layer_positions[enc->layer_positions.size() - enc->stats.bspline.refine_layers - 1];
    double d = 0, largest = 0;
    for (size_t i = 0; i < a->positions.size(); ++i) {
      d = std::max(d, double(std::abs(a->positions[i] - b->positions[i])));
      largest = std::max(largest, double(std::abs(a->positions[i])));
    }
    const double cells_step = std::ldexp(c.o.refine_step, c.o.refine_splits);
    const double bound = kPerturbation * test::Diagonal(base) + 4 * FLT_EPSILON * largest +
                         (c.o.refine_splits > 0 ? cells_step : 0.0);
    EXPECT_LE(d, bound);
    double& worst = c.o.refine_splits > 0 ? worst_split : worst_plain;
    worst = std::max(worst, d / (kPerturbation * test::Diagonal(base)));
  }
  std::printf("largest difference: %.3g x the base's without split layers, %.3g x with them\n", worst_plain,
              worst_split);
}

}  // namespace
}  // namespace splinemesh
