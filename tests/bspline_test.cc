// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Geometry mode bspline: exact connectivity, no cracks at any layer, every
// layer prefix decodes to what the encoder predicted, error falling with the
// layers, discs, determinism, rate targets, damaged streams.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <thread>

#include "bspline/geometry_bspline.h"
#include "bspline/parameterization.h"
#include "bspline/patch_disc.h"
#include "bspline/patches_section.h"
#include "bspline/segmentation.h"
#include "bspline/surface_fit.h"
#include "connectivity/surface.h"
#include "mesh_io.h"
#include "scale.h"
#include "splinemesh/splinemesh.h"
#include "test_meshes.h"
#include "test_surface.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

EncodeOptions Bspline(uint32_t patches = 12, int grid = 10) {
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = patches;
  o.grid = grid;
  o.tg_component_vertices = 0;  // every component gets patches, however small
  return o;
}

using test::Diagonal;

void ExpectNoCracks(const Mesh& in, const std::vector<float>& pos, const std::vector<uint32_t>& vertex_map) {
  EXPECT_EQ(test::CrackedVertex(in, pos, vertex_map), "");
}

class BsplineGenerated : public ::testing::TestWithParam<std::pair<std::string, Mesh>> {};

TEST_P(BsplineGenerated, RoundTripEveryLayerPrefix) {
  const Mesh& input = GetParam().second;
  auto enc = Encode(input, Bspline());
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(test::CompareConnectivity(input, *dec, enc->vertex_map, enc->face_map), "");
  if (input.num_faces() == 0) return;
  ASSERT_FALSE(enc->layer_prefix.empty());
  ASSERT_EQ(enc->layer_prefix.size(), enc->layer_positions.size());
  EXPECT_EQ(enc->layer_prefix.back(), enc->bytes.size());
  EXPECT_EQ(dec->positions, enc->layer_positions.back());
  for (size_t k = 0; k < enc->layer_prefix.size(); ++k) {
    SCOPED_TRACE("layer " + std::to_string(k + 1));
    DecodeOptions by_count;
    by_count.layers = int(k + 1);
    auto a = Decode(enc->bytes.data(), enc->bytes.size(), by_count);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    EXPECT_EQ(a->positions, enc->layer_positions[k]);
    EXPECT_EQ(a->indices, dec->indices);  // full connectivity at every layer
    DecodeOptions prefix;
    prefix.allow_prefix = true;
    auto b = Decode(enc->bytes.data(), enc->layer_prefix[k], prefix);
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    EXPECT_EQ(b->positions, enc->layer_positions[k]);
    ExpectNoCracks(input, enc->layer_positions[k], enc->vertex_map);
    // A prefix is not a stream without allow_prefix.
    if (enc->layer_prefix[k] < enc->bytes.size()) {
      EXPECT_FALSE(Decode(enc->bytes.data(), enc->layer_prefix[k]).ok());
    }
  }
}

TEST_P(BsplineGenerated, Deterministic) {
  const Mesh& input = GetParam().second;
  auto a = Encode(input, Bspline());
  auto b = Encode(input, Bspline());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(a->bytes, b->bytes);
}

TEST_P(BsplineGenerated, SessionEncodesLikeFreshEncodes) {
  // One analysis, several rates: each stream is byte for byte what a fresh
  // Encode with the same options writes.
  const Mesh& input = GetParam().second;
  auto session = EncoderSession::Create(input, Bspline());
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  for (uint32_t control : {200u, 900u, 0u}) {
    EncodeOptions o = Bspline();
    o.control_bytes = control;
    o.layers = control == 900 ? 2 : 4;
    auto fresh = Encode(input, o);
    auto again = (*session)->Encode(o);
    ASSERT_TRUE(fresh.ok()) << fresh.status().ToString();
    ASSERT_TRUE(again.ok()) << again.status().ToString();
    EXPECT_EQ(again->bytes, fresh->bytes) << control;
    EXPECT_EQ(again->layer_positions, fresh->layer_positions) << control;
    EXPECT_EQ(again->vertex_map, fresh->vertex_map);
  }
}

TEST(Bspline, SmallComponentsAreCodedInTg) {
  // A sphere large enough for patches, and small parts that are not: the
  // small ones go to the tg coder inside the same stream, at position_bits.
  const Mesh input = test::Concat({test::Icosphere(4), test::Tetrahedron(), test::Torus(6, 4), test::SingleTriangle()});
  EncodeOptions o = Bspline(12, 10);
  o.tg_component_vertices = -1;  // below grid * grid = 100 welded vertices
  o.position_bits = 14;
  auto enc = Encode(input, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  EXPECT_EQ(enc->stats.bspline.tg_components, 3u);
  EXPECT_EQ(enc->stats.bspline.tg_vertices, 4u + 24u + 3u);
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(test::CompareConnectivity(input, *dec, enc->vertex_map, enc->face_map), "");
  EXPECT_EQ(dec->positions, enc->layer_positions.back());
  // The small parts are within 14-bit quantization of their own box; every
  // layer prefix gives them the same positions.
  const uint32_t sphere_vertices = test::Icosphere(4).num_vertices();
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (uint32_t v = sphere_vertices; v < input.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], double(input.positions[3 * v + k]));
      hi[k] = std::max(hi[k], double(input.positions[3 * v + k]));
    }
  }
  const double step = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / ((1 << 14) - 1);
  for (size_t v = 0; v < enc->vertex_map.size(); ++v) {
    const uint32_t s = enc->vertex_map[v];
    if (s < sphere_vertices) continue;
    for (size_t k = 0; k < enc->layer_positions.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(enc->layer_positions[k][3 * v + c], input.positions[3 * s + c], 0.51 * step + 1e-6);
        EXPECT_EQ(enc->layer_positions[k][3 * v + c], enc->layer_positions[0][3 * v + c]);
      }
    }
  }
  // Only tiny components: no patch, no layer, still a valid stream.
  auto tiny = Encode(test::Concat({test::Tetrahedron(), test::SingleTriangle()}), o);
  ASSERT_TRUE(tiny.ok()) << tiny.status().ToString();
  EXPECT_EQ(tiny->stats.bspline.patches, 0u);
  EXPECT_TRUE(tiny->layer_prefix.empty());
  auto tiny_dec = Decode(tiny->bytes.data(), tiny->bytes.size());
  ASSERT_TRUE(tiny_dec.ok()) << tiny_dec.status().ToString();
}

std::vector<std::pair<std::string, Mesh>> BsplineMeshes() {
  std::vector<std::pair<std::string, Mesh>> all;
  for (auto& [name, mesh] : test::AllGeneratedMeshes()) {
    // Each kind once: closed, open, genus, components, non-manifold, seams.
    if (name == "uv_sphere" || name == "torus" || name == "genus3" || name == "disc" || name == "components" ||
        name == "bowtie" || name == "fin_edge3" || name == "degenerate" || name == "seams" ||
        name == "single_triangle" || name == "multi_edge" || name == "isolated" || name == "empty") {
      all.emplace_back(name, mesh);
    }
  }
  return all;
}

// Inspect's structure pass reads the patches section's counts back.
TEST_P(BsplineGenerated, InspectReportsThePatches) {
  // Every component in patches, and small components in tg (the default).
  for (int tg_component_vertices : {0, -1}) {
    EncodeOptions o = Bspline();
    o.tg_component_vertices = tg_component_vertices;
    auto enc = Encode(GetParam().second, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    auto st = Inspect(enc->bytes.data(), enc->bytes.size(), InspectDepth::kStructure);
    ASSERT_TRUE(st.ok()) << st.status().ToString();
    const BsplineStats& e = enc->stats.bspline;
    const BsplineStats& b = st->bspline;
    EXPECT_EQ(b.patches, e.patches);
    EXPECT_EQ(b.grid, e.grid);
    EXPECT_EQ(b.cut_paths, e.cut_paths);
    EXPECT_EQ(b.cut_edges, e.cut_edges);
    EXPECT_EQ(b.tg_components, e.tg_components);
    EXPECT_EQ(b.tg_vertices, e.tg_vertices);
    EXPECT_EQ(b.patch_faces, e.patch_faces);
    EXPECT_EQ(b.patch_boundary, e.patch_boundary);
    EXPECT_EQ(b.layer_bytes, e.layer_bytes);
    EXPECT_EQ(b.layer_prefix, e.layer_prefix);
    EXPECT_EQ(st->splits, enc->stats.splits);
    EXPECT_EQ(st->merges, enc->stats.merges);
  }
}

INSTANTIATE_TEST_SUITE_P(Generated, BsplineGenerated, ::testing::ValuesIn(BsplineMeshes()),
                         [](const auto& info) { return info.param.first; });

// The encoder's per-vertex wedge counts (BsplineStats::vertex_wedges) on
// closed meshes: one per decoded vertex, none zero (every vertex is on a
// patch), and the vertices on seams (two or more wedges) account for every
// wedge of every patch's boundary loop (patch_boundary, what the stream
// says) but the tips of the cut paths that end inside a patch (one wedge,
// on its loop once).
TEST(Bspline, VertexWedgesAccountForTheBoundaryLoops) {
  for (const Mesh& mesh : {test::Torus(40, 20), test::UvSphere(30, 16)}) {
    auto enc = Encode(mesh, Bspline(6, 6));
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    const BsplineStats& b = enc->stats.bspline;
    ASSERT_EQ(b.vertex_wedges.size(), enc->vertex_map.size());
    uint64_t seam_wedges = 0, seams = 0;
    for (uint8_t w : b.vertex_wedges) {
      EXPECT_GT(w, 0);
      if (w >= 2) {
        seam_wedges += w;
        ++seams;
      }
    }
    uint64_t loops = 0;
    for (uint32_t l : b.patch_boundary) loops += l;
    EXPECT_GT(seams, 0u);
    EXPECT_LE(seam_wedges, loops);
    EXPECT_LE(loops - seam_wedges, b.cut_paths);
  }
}

// EncodeOptions::measure_geometric_map only measures: the stream is byte
// for byte the same, the fit's errors are reported either way, and the
// geometric map's only when asked for.
TEST(Bspline, GeometricMapMeasuresWithoutChangingTheStream) {
  const Mesh mesh = test::Torus(40, 20);
  EncodeOptions o = Bspline(6, 6);
  auto plain = Encode(mesh, o);
  o.measure_geometric_map = true;
  auto measured = Encode(mesh, o);
  ASSERT_TRUE(plain.ok() && measured.ok());
  EXPECT_EQ(plain->bytes, measured->bytes);
  const BsplineStats &a = plain->stats.bspline, &b = measured->stats.bspline;
  EXPECT_GT(a.fit_rms_error, 0);
  EXPECT_LE(a.fit_rms_error, a.fit_max_error);
  EXPECT_EQ(a.fit_max_error, *std::max_element(a.patch_fit_max_error.begin(), a.patch_fit_max_error.end()));
  EXPECT_EQ(a.geometric_fit_rms_error, -1);
  EXPECT_EQ(b.fit_rms_error, a.fit_rms_error);
  EXPECT_GT(b.geometric_fit_rms_error, 0);
  EXPECT_LE(b.geometric_fit_rms_error, b.geometric_fit_max_error);
  // A torus's triangles are far from equilateral (long around the tube):
  // the geometric map is another map, so its fit errs differently.
  EXPECT_NE(b.geometric_fit_rms_error, b.fit_rms_error);
  // The geometric map does not depend on the model's scale (1024: exact in
  // binary32): both errors scale with it.
  Mesh big = mesh;
  for (float& x : big.positions) x *= 1024;
  auto scaled = Encode(big, o);
  ASSERT_TRUE(scaled.ok());
  const BsplineStats& c = scaled->stats.bspline;
  EXPECT_NEAR(c.fit_rms_error / 1024, b.fit_rms_error, 1e-6 * b.fit_rms_error);
  EXPECT_NEAR(c.geometric_fit_rms_error / 1024, b.geometric_fit_rms_error, 1e-6 * b.geometric_fit_rms_error);
}

// Degree-2 B-splines reproduce affine maps, so both fitters must recover
// x = u, y = v, z = 2u - 3v + 1 from a regular triangulated grid of samples.
TEST(Bspline, BothFittersReproduceAnAffineMap) {
  const int k = 21;
  std::vector<double> uv, xyz;
  std::vector<uint32_t> tris;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) {
      const double u = double(i) / (k - 1), v = double(j) / (k - 1);
      uv.insert(uv.end(), {u, v});
      xyz.insert(xyz.end(), {u, v, 2 * u - 3 * v + 1});
      if (i + 1 < k && j + 1 < k) {
        const uint32_t a = uint32_t(j * k + i);
        tris.insert(tris.end(), {a, a + 1, a + uint32_t(k) + 1, a, a + uint32_t(k) + 1, a + uint32_t(k)});
      }
    }
  }
  const BSplineBasis basis{8, 2};
  std::vector<double> direct, resampled;
  ASSERT_TRUE(FitSurface(basis, uv, xyz, 1e-6, &direct).ok());
  ASSERT_TRUE(FitSurfaceResampled(basis, uv, xyz, tris, 30, &resampled).ok());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> t(0, 1);
  for (int s = 0; s < 200; ++s) {
    const double u = t(rng), v = t(rng);
    const double want[3] = {u, v, 2 * u - 3 * v + 1};
    double a[3], b[3];
    EvaluateSurface(basis, direct.data(), u, v, a);
    EvaluateSurface(basis, resampled.data(), u, v, b);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(a[c], want[c], 1e-4);
      EXPECT_NEAR(b[c], want[c], 1e-6);
    }
  }
  std::vector<double> out;
  EXPECT_FALSE(FitSurfaceResampled(basis, uv, xyz, tris, 5, &out).ok()) << "fewer samples than control points";
}

// The surface normal S_u x S_v (the first derivatives of the basis, Piegl
// and Tiller A2.3) against central differences of the surface, for degrees
// 1 to 3, inside knot spans and on knots, and the derivatives of the basis
// sum to 0 (the basis sums to 1).
TEST(Bspline, SurfaceNormalIsTheCrossProductOfTheDerivatives) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int p = 1; p <= 3; ++p) {
    const BSplineBasis b{7, p};
    std::vector<double> ctl(size_t(b.n) * b.n * 3);
    for (double& x : ctl) x = unit(rng);
    for (int trial = 0; trial < 200; ++trial) {
      double u = unit(rng) * 0.96 + 0.02, v = unit(rng) * 0.96 + 0.02;
      if (trial % 10 == 0) u = 2.0 / (b.n - p);  // an interior knot, k / (n - p)
      double N[kMaxDegree + 1], dN[kMaxDegree + 1];
      b.EvaluateWithDerivative(u, N, dN);
      double sum = 0;
      for (int i = 0; i <= p; ++i) sum += dN[i];
      EXPECT_NEAR(sum, 0.0, 1e-9);
      const double h = 1e-6;
      double a[3], c[3], d[3], e[3], n[3];
      EvaluateSurface(b, ctl.data(), u + h, v, a);
      EvaluateSurface(b, ctl.data(), u - h, v, c);
      EvaluateSurface(b, ctl.data(), u, v + h, d);
      EvaluateSurface(b, ctl.data(), u, v - h, e);
      double su[3], sv[3];
      for (int k = 0; k < 3; ++k) {
        su[k] = (a[k] - c[k]) / (2 * h);
        sv[k] = (d[k] - e[k]) / (2 * h);
      }
      const double want[3] = {su[1] * sv[2] - su[2] * sv[1], su[2] * sv[0] - su[0] * sv[2], su[0] * sv[1] - su[1] * sv[0]};
      EvaluateSurfaceNormal(b, ctl.data(), u, v, n);
      if (p == 1 && trial % 10 == 0) continue;  // degree 1 has no derivative on a knot
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(n[k], want[k], 1e-4 * (1 + std::abs(want[k]))) << "degree " << p;
    }
  }
}

TEST(Bspline, ResampledFitEncodesAndDecodes) {
  const Mesh mesh = test::UvSphere(24, 48);
  EncodeOptions direct = Bspline(), resampled = Bspline();
  direct.control_bytes = resampled.control_bytes = 6000;
  resampled.resampled_fit = true;
  auto a = Encode(mesh, direct);
  auto b = Encode(mesh, resampled);
  ASSERT_TRUE(a.ok() && b.ok());
  auto da = Decode(a->bytes.data(), a->bytes.size());
  auto db = Decode(b->bytes.data(), b->bytes.size());
  ASSERT_TRUE(da.ok() && db.ok());
  const double ea = RmsVertexError(mesh, da->positions, a->vertex_map), eb = RmsVertexError(mesh, db->positions, b->vertex_map);
  EXPECT_LT(ea, 0.002 * Diagonal(mesh));
  EXPECT_LT(eb, 0.005 * Diagonal(mesh));
  EXPECT_LT(eb, 3 * ea + 1e-9) << "resampled fit far worse than the direct fit";
  ExpectNoCracks(mesh, db->positions, b->vertex_map);
}

using test::SurfaceOf;
using test::WholeDisc;

// The configuration that made two decoders disagree: interior wedges all of
// whose other neighbours lie on one side of the square. Their faces have zero
// area in exact arithmetic; rounding can leave them a few ulps either side
// of 0, which a threshold near 0 (the old 1e-300) turns into a different
// stretch weight. Here: a "bump" on each side of a grid (the boundary edge
// (a, c) becomes interior, with new boundary vertices b1, b2 and interior
// vertices v1, v2 that see only each other and a, b1, b2, c). Their faces
// must count as degenerate (kDegenerateArea2) and the two solver orderings
// agree to rounding. (In this construction both orderings happen to round
// the bump exactly; the outside decoder met the rounding on larger meshes,
// which the end-to-end test below decodes.)
TEST(Parameterization, ZeroAreaFacesDoNotDependOnRounding) {
  Mesh m = test::Grid(16, 16);
  const PatchDisc plain = WholeDisc(m);
  ASSERT_TRUE(plain.is_disc());
  const std::vector<uint32_t>& loop = plain.loops[0];
  ASSERT_EQ(loop.size(), 64u);  // each bump adds 2 boundary wedges, away from the corners
  std::vector<uint32_t> bump_vertices;
  for (size_t side = 0; side < 4; ++side) {
    // The loop starts at its lowest vertex; corners sit near its quarter
    // points, so the middle of each quarter is inside one side.
    size_t start = 0;
    for (size_t i = 1; i < loop.size(); ++i) {
      if (plain.wedge_vertex[Wedge(loop[i])] < plain.wedge_vertex[Wedge(loop[start])]) start = i;
    }
    const size_t at = (start + 16 * side + 7) % loop.size();
    const uint32_t a = plain.wedge_vertex[Wedge(loop[at])].value(),
                   c = plain.wedge_vertex[Wedge(loop[(at + 1) % loop.size()])].value();
    const uint32_t b1 = m.num_vertices(), b2 = b1 + 1, v1 = b1 + 2, v2 = b1 + 3;
    for (int k = 0; k < 12; ++k) m.positions.push_back(0.5f * float(k));
    // The boundary half-edge a -> c is the grid face's own (interior on its
    // left); the new faces take c -> a, a -> b1 -> b2 -> c becomes the
    // boundary, and the interior vertices v1, v2 (joined to each other, so
    // that the solve couples them) see only a, b1, b2 and c besides.
    m.indices.insert(m.indices.end(), {c, a, v1, v1, a, b1, v1, b1, v2, v2, b1, b2, v2, b2, c, v2, c, v1});
    bump_vertices.push_back(v1);
    bump_vertices.push_back(v2);
  }
  const PatchDisc d = WholeDisc(m);
  ASSERT_TRUE(d.is_disc()) << "euler " << d.euler << ", " << d.loops.size() << " loops";
  std::vector<double> amd, natural;
  ASSERT_TRUE(Parameterize(d, kStretchSteps, &amd, SolverOrdering::kAmd).ok());
  ASSERT_TRUE(Parameterize(d, kStretchSteps, &natural, SolverOrdering::kNatural).ok());
  double diff = 0;
  for (size_t i = 0; i < amd.size(); ++i) diff = std::max(diff, std::abs(amd[i] - natural[i]));
  EXPECT_LE(diff, 1e-12);
  int on_side = 0, zero_faces = 0;
  for (uint32_t w = 0; w < d.num_wedges(); ++w) {
    if (std::find(bump_vertices.begin(), bump_vertices.end(), d.wedge_vertex[Wedge(w)].value()) == bump_vertices.end()) continue;
    const double u = amd[2 * w], t = amd[2 * w + 1];
    on_side += std::min({u, 1 - u, t, 1 - t}) <= 1e-12;
  }
  for (uint32_t f = 0; f < d.faces.size(); ++f) {
    const uint32_t* w = &d.corner_wedge[3 * f];
    const double area2 = (amd[2 * w[1]] - amd[2 * w[0]]) * (amd[2 * w[2] + 1] - amd[2 * w[0] + 1]) -
                         (amd[2 * w[2]] - amd[2 * w[0]]) * (amd[2 * w[1] + 1] - amd[2 * w[0] + 1]);
    zero_faces += std::abs(area2) <= kDegenerateArea2;
  }
  EXPECT_EQ(on_side, 8) << "every bump's interior vertices lie on a side of the square";
  EXPECT_GE(zero_faces, 24) << "six zero-area faces per bump";
}

// A disc and a torus in one patch have Euler characteristic 1 + 0 and one
// boundary loop: only the connectivity test tells them from a disc (and
// their parameterization system would be singular).
TEST(Bspline, DiscTestRequiresOneComponent) {
  const Mesh disc = test::Disc(4, 12), both = test::Concat({test::Disc(4, 12), test::Torus(12, 8)});
  for (const Mesh* m : {&disc, &both}) {
    const PatchDisc d = WholeDisc(*m);
    EXPECT_EQ(d.euler, 1);
    EXPECT_EQ(d.loops.size(), 1u);
    EXPECT_EQ(d.components, m == &disc ? 1u : 2u);
    EXPECT_EQ(d.is_disc(), m == &disc);
  }
}

// Encoders on several threads at once give the bytes one encoder gives
// alone. (METIS keeps its random generator process-wide; concurrent
// segmentations drew from each other's sequence and chose other patches.)
TEST(Bspline, ConcurrentEncodesAreDeterministic) {
  const Mesh mesh = test::Torus(48, 24);
  EncodeOptions o = Bspline(16, 8);
  auto alone = Encode(mesh, o);
  ASSERT_TRUE(alone.ok()) << alone.status().ToString();
  constexpr int kThreads = 4;
  std::vector<std::vector<uint8_t>> bytes(kThreads);
  std::vector<std::thread> threads;
  for (int round = 0; round < 3; ++round) {
    threads.clear();
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        auto e = Encode(mesh, o);
        if (e.ok()) bytes[size_t(t)] = e->bytes;
      });
    }
    for (std::thread& t : threads) t.join();
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(bytes[size_t(t)], alone->bytes) << "round " << round << " thread " << t;
  }
}

TEST(Bspline, ErrorFallsWithEveryLayer) {
  const Mesh mesh = test::Icosphere(4);
  EncodeOptions o = Bspline(20, 12);
  o.layers = 5;
  o.control_bytes = 6000;
  o.monotone_layers = false;  // every JPEG 2000 layer, as asked (its largest error may rise: see below)
  auto enc = Encode(mesh, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_EQ(enc->layer_positions.size(), 5u);
  double prev = 1e300;
  for (size_t k = 0; k < enc->layer_positions.size(); ++k) {
    const double e = RmsVertexError(mesh, enc->layer_positions[k], enc->vertex_map);
    EXPECT_LE(e, prev) << "layer " << k + 1;
    prev = e;
  }
  // The last layer is a close fit of a sphere.
  EXPECT_LT(prev / Diagonal(mesh), 0.002);
}

TEST(Bspline, NonRisingLayersKeepsTheLastAndDropsLayersBelowALaterOne) {
  using V = std::vector<size_t>;
  auto keep = [](std::vector<double> max, std::vector<double> rms = {}) {
    std::vector<LayerError> e;
    for (size_t k = 0; k < max.size(); ++k) e.push_back({max[k], rms.empty() ? 1.0 : rms[k]});
    return NonRisingLayers(e);
  };
  EXPECT_EQ(keep({}), V{});
  EXPECT_EQ(keep({1.0}), V{0});
  EXPECT_EQ(keep({3, 2, 1}), (V{0, 1, 2}));
  EXPECT_EQ(keep({5, 3, 4, 2}), (V{0, 2, 3}));   // 3 then 4: the 3 goes
  EXPECT_EQ(keep({1, 2, 3}), (V{2}));            // only the last is left
  EXPECT_EQ(keep({9, 4, 6, 5, 7, 1}), (V{0, 4, 5}));
  // The same largest error: the RMS error decides; a layer with both the
  // same shows nothing new and goes.
  EXPECT_EQ(keep({2, 2}, {3, 1}), (V{0, 1}));
  EXPECT_EQ(keep({2, 2}, {1, 1}), (V{1}));
  EXPECT_EQ(keep({2, 2}, {1, 3}), (V{1}));
}

// Layers the encoder places: the largest vertex error falls or stays from
// each layer to the next, the layers merged for it are counted, and without
// the rule the same layers do rise (so the rule is what keeps them
// falling). Layers the caller places stay where they are asked for
// (LayerRatesPlaceTheLayers).
TEST(Bspline, VertexErrorNeverRisesFromLayerToLayer) {
  const Mesh mesh = test::Icosphere(4);
  EncodeOptions o = Bspline(20, 12);
  o.layers = 12;
  o.control_bytes = 6000;
  auto errors = [&](const EncodedMesh& e) {
    std::vector<LayerError> r;
    for (const std::vector<float>& pos : e.layer_positions) {
      r.push_back({MaxVertexError(mesh, pos, e.vertex_map), RmsVertexError(mesh, pos, e.vertex_map)});
    }
    return r;
  };
  EncodeOptions free_layers = o;
  free_layers.monotone_layers = false;
  auto unruled = Encode(mesh, free_layers);
  ASSERT_TRUE(unruled.ok()) << unruled.status().ToString();
  ASSERT_EQ(unruled->layer_positions.size(), 12u);
  EXPECT_EQ(unruled->stats.bspline.merged_layers, 0u);
  const std::vector<LayerError> before = errors(*unruled);
  const size_t rises = 12 - NonRisingLayers(before).size();
  EXPECT_GT(rises, 0u) << "the layers do not rise here: the test checks nothing";

  auto enc = Encode(mesh, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  const std::vector<LayerError> after = errors(*enc);
  EXPECT_EQ(after.size() + enc->stats.bspline.merged_layers, 12u);
  EXPECT_LT(after.size(), 12u);
  for (size_t k = 1; k < after.size(); ++k) {
    EXPECT_LE(after[k].max, after[k - 1].max) << "layer " << k + 1;
    if (after[k].max == after[k - 1].max) {
      EXPECT_LT(after[k].rms, after[k - 1].rms) << "layer " << k + 1;
    }
  }
  // The last layer keeps its size and so its error, near enough.
  EXPECT_NEAR(after.back().max, before.back().max, 0.1 * before.back().max);
  // And its budget: both codestreams end at the last target, from below
  // (OpenJPEG meets it a little more or less closely with other layers).
  ASSERT_FALSE(enc->stats.bspline.layer_bytes.empty());
  EXPECT_LE(enc->stats.bspline.layer_bytes.back(), o.control_bytes);
  EXPECT_NEAR(double(enc->stats.bspline.layer_bytes.back()), double(unruled->stats.bspline.layer_bytes.back()),
              0.02 * o.control_bytes);
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  EXPECT_EQ(dec->positions, enc->layer_positions.back());
}

// Labels renumbered in order of their first face; `count` gets how many.
std::vector<uint32_t> InFirstFaceOrder(const std::vector<uint32_t>& labels, uint32_t* count) {
  std::map<uint32_t, uint32_t> renumber;
  std::vector<uint32_t> out;
  for (uint32_t l : labels) out.push_back(renumber.emplace(l, uint32_t(renumber.size())).first->second);
  *count = uint32_t(renumber.size());
  return out;
}

// Per face: the nearest of `seeds` points to its centroid (a segmentation
// with straight-ish boundaries, like the encoder's).
std::vector<uint32_t> NearestSeed(const Mesh& m, int seeds) {
  std::vector<uint32_t> labels(m.num_faces());
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) c[a] += m.positions[3 * size_t(m.indices[3 * f + k]) + a];
    }
    double best = 1e300;
    for (int i = 0; i < seeds; ++i) {
      const double t = 2.399963 * i, z = 1 - 2 * (i + 0.5) / seeds, r = std::sqrt(1 - z * z);
      const double d = std::pow(c[0] / 3 - r * std::cos(t), 2) + std::pow(c[1] / 3 - r * std::sin(t), 2) +
                       std::pow(c[2] / 3 - z, 2);
      if (d < best) best = d, labels[f] = uint32_t(i);
    }
  }
  return labels;
}

// The patch labels of both codings (per face before 1.8, as boundaries from
// 1.8) decode to exactly the labels coded, whatever their shape: one patch,
// patches in many pieces (random labels: junctions everywhere), nearest-seed
// regions, on closed and open surfaces, several components, a vertex with
// two fans (the bowtie) and one of 24 corners. Damaged 1.8 data decodes to an error or to
// labels in range, never a crash.
TEST(PatchLabels, BothCodingsRoundTripExactly) {
  const std::vector<std::pair<std::string, Mesh>> meshes = {
      {"icosphere", test::Icosphere(3)},
      {"disc", test::Disc(6, 12)},
      {"wide fan", test::Disc(3, 24)},  // a centre of 24 corners: turns beyond the bit trees
      {"hole_plate", test::HolePlate(2, 6)},
      {"components", test::Concat({test::Icosphere(2), test::Torus(16, 8), test::Disc(3, 8)})},
      {"bowtie", test::Bowtie()},
      {"grid", test::Grid(9, 7)}};
  std::mt19937 rng(5);
  for (const auto& [name, mesh] : meshes) {
    const Surface s = test::SurfaceOf(mesh);
    const uint32_t nf = s.num_faces();
    std::vector<std::pair<std::string, std::vector<uint32_t>>> labelings;
    labelings.emplace_back("one patch", std::vector<uint32_t>(nf, 0));
    std::vector<uint32_t> random(nf), blocks(nf);
    for (uint32_t f = 0; f < nf; ++f) random[f] = uint32_t(rng() % 5), blocks[f] = f / std::max(1u, nf / 7);
    labelings.emplace_back("random", random);
    labelings.emplace_back("blocks", blocks);
    labelings.emplace_back("nearest seed", NearestSeed(mesh, 9));
    for (const auto& [what, raw] : labelings) {
      SCOPED_TRACE(name + ", " + what);
      uint32_t count = 0;
      const std::vector<uint32_t> labels = InFirstFaceOrder(raw, &count);
      for (int minor : {7, 8}) {
        std::vector<uint8_t> bytes;
        ASSERT_TRUE(EncodePatchLabels(s, count, labels, minor, &bytes).ok());
        std::vector<uint32_t> back;
        const Status st = DecodePatchLabels(bytes.data(), bytes.size(), s, count, minor, &back);
        ASSERT_TRUE(st.ok()) << minor << ": " << st.ToString();
        EXPECT_EQ(back, labels) << "version 1." << minor;
        if (minor != 8) continue;
        for (int trial = 0; trial < 40 && !bytes.empty(); ++trial) {
          std::vector<uint8_t> bad = bytes;
          bad[rng() % bad.size()] ^= uint8_t(1u << (rng() % 8));
          if (trial % 4 == 0) bad.resize(rng() % bad.size());
          std::vector<uint32_t> got;
          if (DecodePatchLabels(bad.data(), bad.size(), s, count, 8, &got).ok()) {
            ASSERT_EQ(got.size(), nf);
            for (uint32_t l : got) ASSERT_LT(l, count);
          }
        }
      }
    }
  }
}

// Cut paths round-trip in both codings, whether they start on their patch's
// border (1.8 codes that start among the border vertices) or inside it (a
// bit, then uniform over all vertices): random walks along the edges inside
// each patch of nearest-seed patches on a sphere and on an open grid, the
// cut the same in both codings.
TEST(PatchLabels, CutPathsRoundTripFromTheBorderAndInside) {
  std::mt19937 rng(9);
  int on_border = 0, inside = 0;
  for (const Mesh& mesh : {test::Icosphere(3), test::Grid(12, 10)}) {
    const Surface s = test::SurfaceOf(mesh);
    uint32_t count = 0;
    const std::vector<uint32_t> labels = InFirstFaceOrder(NearestSeed(mesh, 6), &count);
    CutPaths paths(count);
    // A walk from a random vertex of patch p, each step across an edge
    // whose two faces are in p.
    auto walk = [&](uint32_t p) {
      std::vector<FaceId> faces;
      for (FaceId f = 0; f < s.num_faces(); ++f) {
        if (labels[f] == p) faces.push_back(f);
      }
      std::vector<VertexId> path = {s.corners[3 * faces[rng() % faces.size()] + rng() % 3]};
      for (int step = 0; step < 6; ++step) {
        const VertexId v = path.back();
        std::vector<VertexId> next;
        for (uint32_t i = s.vertex_start[v]; i < s.vertex_start[v + 1]; ++i) {
          const CornerId c = s.vertex_corners[i];
          const CornerId o = s.opposite[PrevCorner(c)];
          if (labels[FaceOf(c)] == p && o != kInvalidId && labels[FaceOf(o)] == p) {
            next.push_back(s.corners[NextCorner(c)]);
          }
        }
        if (next.empty()) break;
        path.push_back(next[rng() % next.size()]);
      }
      return path;
    };
    for (uint32_t p = 0; p < count; ++p) {
      for (int k = 0; k < 4; ++k) {
        std::vector<VertexId> path = walk(p);
        if (path.size() >= 2) paths[p].push_back(std::move(path));
      }
    }
    std::vector<uint8_t> cut7;
    for (int minor : {7, 8}) {
      SCOPED_TRACE("version 1." + std::to_string(minor));
      std::vector<uint8_t> bytes;
      ASSERT_TRUE(EncodePatchLabels(s, count, labels, minor, &bytes, &paths).ok());
      std::vector<uint32_t> back;
      CutPaths back_paths;
      std::vector<uint8_t> cut;
      const Status st = DecodePatchLabels(bytes.data(), bytes.size(), s, count, minor, &back, &back_paths, &cut);
      ASSERT_TRUE(st.ok()) << st.ToString();
      EXPECT_EQ(back, labels);
      EXPECT_EQ(back_paths, paths);
      if (minor == 7) cut7 = cut;
      EXPECT_EQ(cut, cut7) << "the two codings cut differently";
      EXPECT_GT(std::count(cut.begin(), cut.end(), 1), 0);
    }
    // Which starts were on their patch's border before the path (the
    // border then: a vertex with a face edge across to another patch or to
    // nothing, or on an earlier path of the patch).
    for (uint32_t p = 0; p < count; ++p) {
      std::vector<uint8_t> border(s.num_vertices, 0);
      for (CornerId c = 0; c < s.corners.size(); ++c) {
        if (labels[FaceOf(c)] != p) continue;
        for (CornerId x : {NextCorner(c), PrevCorner(c)}) {
          if (s.opposite[x] == kInvalidId || labels[FaceOf(s.opposite[x])] != p) border[s.corners[c]] = 1;
        }
      }
      for (const auto& path : paths[p]) {
        ++(border[path[0]] ? on_border : inside);
        for (VertexId v : path) border[v] = 1;
      }
    }
  }
  EXPECT_GT(on_border, 0);
  EXPECT_GT(inside, 0);
}

// Coded as boundaries (1.8), a segmentation like the encoder's costs well
// under the per-face labels of 1.7 (homer's 15 patches: 253 -> 152 bytes).
TEST(PatchLabels, BoundariesCostLessThanFaceLabels) {
  const Mesh mesh = test::Icosphere(5);
  const Surface s = test::SurfaceOf(mesh);
  uint32_t count = 0;
  const std::vector<uint32_t> labels = InFirstFaceOrder(NearestSeed(mesh, 24), &count);
  ASSERT_EQ(count, 24u);
  std::vector<uint8_t> faces, boundaries;
  ASSERT_TRUE(EncodePatchLabels(s, count, labels, 7, &faces).ok());
  ASSERT_TRUE(EncodePatchLabels(s, count, labels, 8, &boundaries).ok());
  std::printf("24 patches on %u faces: face labels %zu bytes, boundaries %zu bytes\n", s.num_faces(), faces.size(),
              boundaries.size());
  EXPECT_LT(double(boundaries.size()), 0.75 * double(faces.size()));
}

TEST(Bspline, EveryPatchIsADiscOnSharedMeshes) {
  const std::vector<std::string> files = test::SharedMeshes();
  if (files.empty()) GTEST_SKIP() << "no shared meshes";
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    auto data = ReadMeshFile(path);
    ASSERT_TRUE(data.ok());
    Mesh mesh;
    mesh.positions = data->positions;
    mesh.indices = data->indices;
    EncodeOptions o = Bspline(50, 16);
    auto enc = Encode(mesh, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    // The decoder rejects a stream whose patch is not a disc; decoding it
    // back checks every patch of every mesh.
    auto dec = Decode(enc->bytes.data(), enc->bytes.size());
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
    EXPECT_EQ(test::CompareConnectivity(mesh, *dec, enc->vertex_map, enc->face_map), "");
    ExpectNoCracks(mesh, dec->positions, enc->vertex_map);
    EXPECT_GE(enc->stats.bspline.patches, 40u);  // about the 50 asked for
  }
}

TEST(Bspline, ByteTargetsAreMetWithinThreePercent) {
  const Mesh mesh = test::Concat({test::Icosphere(5), test::Torus(80, 40)});
  for (double bpv : {3.0, 5.0, 8.0}) {
    EncodeOptions o = Bspline(30, 16);
    o.target_bpv = bpv;
    auto enc = Encode(mesh, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    const double target = bpv * mesh.num_vertices() / 8.0;
    EXPECT_LE(std::abs(double(enc->bytes.size()) - target), 0.03 * target) << bpv << " bpv";
  }
  // Too small a target is a clear error.
  EncodeOptions tiny = Bspline(30, 16);
  tiny.target_bytes = 100;
  auto r = Encode(mesh, tiny);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("too small"), std::string::npos);
}

// EncodeOptions::layer_bpv places each control layer: as many layers, each
// prefix within 3% below its rate (the whole stream is the last), and
// rates that cannot be met are clear errors.
TEST(Bspline, LayerRatesPlaceTheLayers) {
  const Mesh mesh = test::Concat({test::Icosphere(5), test::Torus(80, 40)});
  EncodeOptions o = Bspline(30, 16);
  o.layer_bpv = {3, 4.5, 6, 9};
  auto enc = Encode(mesh, o);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_EQ(enc->layer_prefix.size(), o.layer_bpv.size());
  EXPECT_EQ(enc->layer_prefix.back(), enc->bytes.size());
  for (size_t k = 0; k < o.layer_bpv.size(); ++k) {
    const double target = o.layer_bpv[k] * mesh.num_vertices() / 8.0;
    EXPECT_LE(double(enc->layer_prefix[k]), target) << k;
    EXPECT_GE(double(enc->layer_prefix[k]), 0.97 * target) << k;
  }
  auto fails = [&](EncodeOptions bad, const char* message) {
    auto r = Encode(mesh, bad);
    ASSERT_FALSE(r.ok()) << message;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(message), std::string::npos) << r.status().message();
  };
  EncodeOptions bad = o;
  bad.layer_bpv = {4, 3};
  fails(bad, "must increase");
  bad.layer_bpv = {0.1, 4};
  fails(bad, "too small");
  bad = o;
  bad.target_bpv = 9;
  fails(bad, "give no layer_bytes");
}

// Decoders that follow the spec agree: a second fill-reducing ordering of
// the parameterization's solves (other rounding) decodes every stream to
// within the spec's bound of the reference, here on generated meshes with
// the layouts that exposed the old fold threshold (degree 1 on 2 x 2 grids,
// many patches) and on every shared mesh with the default layout.
TEST(Bspline, SecondSolverOrderingAgreesWithinTheBound) {
  constexpr double kBound = 1e-6;  // of the bounding-box diagonal (spec, "Numerical accuracy")
  struct Case {
    std::string name;
    Mesh mesh;
    EncodeOptions o;
  };
  std::vector<Case> cases;
  for (auto& [name, mesh] : test::AllGeneratedMeshes()) {
    if (mesh.num_faces() < 20) continue;
    cases.push_back({name + " 12x10^2", mesh, Bspline()});
    EncodeOptions d1 = Bspline(4, 2);
    d1.degree = 1;
    cases.push_back({name + " degree 1, 4x2^2", mesh, d1});
    cases.push_back({name + " 40x3^2", mesh, Bspline(40, 3)});
  }
  for (const std::string& path : test::SharedMeshes()) {
    auto data = ReadMeshFile(path);
    if (!data.ok()) continue;
    Mesh m;
    m.positions = data->positions;
    m.indices = data->indices;
    EncodeOptions o;
    o.mode = GeometryMode::kBspline;
    cases.push_back({path, m, o});
    if (m.num_vertices() < 20000) {
      EncodeOptions many = o;
      many.patches = 200;
      many.grid = 4;
      cases.push_back({path + " 200x4^2", m, many});
    }
  }
  double worst = 0;
  std::string worst_case;
  int decoded = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto enc = Encode(c.mesh, c.o);
    if (!enc.ok()) continue;  // a layout some tiny meshes cannot take
    auto a = Decode(enc->bytes.data(), enc->bytes.size());
    DecodeOptions second;
    second.second_solver_ordering = true;
    auto b = Decode(enc->bytes.data(), enc->bytes.size(), second);
    ASSERT_TRUE(a.ok() && b.ok());
    ++decoded;
    Mesh reference;
    reference.positions = a->positions;
    const double diag = Diagonal(reference);  // of the reference's decoded positions, as the spec has it
    double d = 0;
    for (size_t i = 0; i < a->positions.size(); ++i) d = std::max(d, double(std::abs(a->positions[i] - b->positions[i])));
    if (d / diag > worst) {
      worst = d / diag;
      worst_case = c.name;
    }
    EXPECT_LE(d, kBound * diag) << c.name;
  }
  EXPECT_GT(decoded, 20);
  std::printf("largest difference: %.3g of the diagonal (%s), %d streams\n", worst, worst_case.c_str(), decoded);
}

TEST(Bspline, DamagedStreamsNeverCrash) {
  const Mesh mesh = test::Concat({test::Icosphere(2), test::Disc(4, 10)});
  auto enc = Encode(mesh, Bspline(6, 6));
  ASSERT_TRUE(enc.ok());
  const std::vector<uint8_t>& bytes = enc->bytes;
  for (size_t n = 0; n < bytes.size(); n += 3) {
    auto r = Decode(bytes.data(), n);
    EXPECT_FALSE(r.ok());
    DecodeOptions p;
    p.allow_prefix = true;
    (void)Decode(bytes.data(), n, p);
  }
  std::mt19937 rng(99);
  for (int trial = 0; trial < 150; ++trial) {
    std::vector<uint8_t> bad = bytes;
    for (int f = 0; f < 3; ++f) bad[rng() % bad.size()] ^= uint8_t(1u << (rng() % 8));
    auto r = Decode(bad.data(), bad.size());
    if (r.ok()) {
      for (uint32_t i : r->indices) ASSERT_LT(i, r->num_vertices());
    }
  }
}

}  // namespace
}  // namespace splinemesh
