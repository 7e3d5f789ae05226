// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Each stage of the pipeline on its own (format/src/README.md): the cut to a
// manifold and its closing, segmentation, patch discs and their
// parameterization, the JPEG 2000 control images, the section headers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "bspline/box.h"
#include "bspline/control_image.h"
#include "bspline/control_section.h"
#include "bspline/j2k.h"
#include "bspline/parameterization.h"
#include "bspline/patch_disc.h"
#include "bspline/patches_section.h"
#include "bspline/reconstruct.h"
#include "bspline/segmentation.h"
#include "connectivity/manifold.h"
#include "connectivity/surface.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "container/byte_io.h"
#include "test_meshes.h"
#include "test_surface.h"

namespace splinemesh {
namespace {

using test::SurfaceOf;
using test::WholeDisc;

double Area2(const std::vector<double>& uv, const uint32_t* w) {
  return (uv[2 * w[1]] - uv[2 * w[0]]) * (uv[2 * w[2] + 1] - uv[2 * w[0] + 1]) -
         (uv[2 * w[2]] - uv[2 * w[0]]) * (uv[2 * w[1] + 1] - uv[2 * w[0] + 1]);
}

// Mean squared L2 stretch (Sander et al.) of the map from each (u, v)
// triangle to an equilateral one, as the stretch steps measure it.
double MeanStretch2(const PatchDisc& d, const std::vector<double>& uv) {
  const double R[3][2] = {{0, 0}, {1, 0}, {0.5, 0.8660254037844386}};
  double sum = 0;
  for (size_t f = 0; f < d.faces.size(); ++f) {
    const uint32_t* w = &d.corner_wedge[3 * f];
    const double s1 = uv[2 * w[0]], t1 = uv[2 * w[0] + 1], s2 = uv[2 * w[1]], t2 = uv[2 * w[1] + 1];
    const double s3 = uv[2 * w[2]], t3 = uv[2 * w[2] + 1];
    const double A = Area2(uv, w);
    double ss[2], st[2];
    for (int c = 0; c < 2; ++c) {
      ss[c] = (R[0][c] * (t2 - t3) + R[1][c] * (t3 - t1) + R[2][c] * (t1 - t2)) / A;
      st[c] = (R[0][c] * (s3 - s2) + R[1][c] * (s1 - s3) + R[2][c] * (s2 - s1)) / A;
    }
    sum += 0.5 * (ss[0] * ss[0] + ss[1] * ss[1] + st[0] * st[0] + st[1] * st[1]);
  }
  return sum / double(d.faces.size());
}

// ------------------------------------------------------------ parameterization

// Tutte's theorem with positive weights and a convex boundary: the map of a
// disc is an embedding, at every stretch step (the weights stay positive).
// The boundary is on the square, and the steps lower the stretch.
TEST(Parameterization, DiscMapsAreEmbeddingsAndStretchFalls) {
  for (const Mesh& m : {test::Disc(6, 24), test::Grid(12, 7), test::Disc(10, 40)}) {
    const PatchDisc d = WholeDisc(m);
    ASSERT_TRUE(d.is_disc());
    std::vector<double> tutte, stretched;
    ASSERT_TRUE(Parameterize(d, 0, &tutte).ok());
    ASSERT_TRUE(Parameterize(d, kStretchSteps, &stretched).ok());
    for (const std::vector<double>* uv : {&tutte, &stretched}) {
      for (size_t f = 0; f < d.faces.size(); ++f) EXPECT_GT(Area2(*uv, &d.corner_wedge[3 * f]), kDegenerateArea2) << f;
      for (double x : *uv) {
        EXPECT_GE(x, 0.0);
        EXPECT_LE(x, 1.0);
      }
      for (uint32_t w : d.loops[0]) {
        const double u = (*uv)[2 * w], v = (*uv)[2 * w + 1];
        EXPECT_LE(std::min({u, 1 - u, v, 1 - v}), 1e-15) << "boundary wedge " << w << " off the square";
      }
    }
    EXPECT_LT(MeanStretch2(d, stretched), MeanStretch2(d, tutte));
  }
}

TEST(Parameterization, RejectsWhatIsNotADisc) {
  const PatchDisc torus = WholeDisc(test::Torus(8, 5));
  ASSERT_FALSE(torus.is_disc());
  std::vector<double> uv;
  EXPECT_FALSE(Parameterize(torus, kStretchSteps, &uv).ok());
}

// ------------------------------------------------------------ manifold cut

// Every undirected edge of the cut mesh has at most two faces, with
// opposite directions; every vertex copy's faces form one fan; the faces
// are the input's over the copies' sources.
void ExpectManifoldOf(const Mesh& in) {
  std::vector<VertexId> faces(in.indices.begin(), in.indices.end());
  ManifoldMesh m = CutToManifold(in.num_vertices(), faces);
  ASSERT_EQ(m.num_real_faces, in.num_faces());
  ASSERT_EQ(m.source.size(), m.num_real_vertices);
  for (uint32_t f = 0; f < m.num_real_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.source[m.corners[3 * f + k]], in.indices[3 * m.source_face[f] + k]) << "face " << f;
    }
  }
  std::map<std::pair<VertexId, VertexId>, int> directed;
  for (uint32_t f = 0; f < m.num_real_faces; ++f) {
    for (int k = 0; k < 3; ++k) ++directed[{m.corners[3 * f + k], m.corners[3 * f + (k + 1) % 3]}];
  }
  for (const auto& [e, n] : directed) EXPECT_EQ(n, 1) << "half-edge " << e.first << "->" << e.second << " repeated";
  for (CornerId h = 0; h < m.twin.size() && h < 3 * m.num_real_faces; ++h) {
    if (m.twin[h] == kInvalidId) continue;
    EXPECT_EQ(m.twin[m.twin[h]], h);
  }
  // Closing: every half-edge gets a twin, one dummy per boundary loop.
  const uint32_t real = m.num_real_vertices;
  const uint32_t loops = CloseBoundaries(&m);
  EXPECT_EQ(m.num_vertices - real, loops);
  for (CornerId h = 0; h < m.twin.size(); ++h) {
    ASSERT_NE(m.twin[h], kInvalidId) << "half-edge " << h << " without a twin after closing";
    EXPECT_EQ(m.twin[m.twin[h]], h);
  }
  // Euler: V - E + F of the closed mesh is even (a sum of spheres with handles).
  const int64_t V = m.num_vertices, F = m.num_faces(), E = 3 * F / 2;
  EXPECT_EQ((V - E + F) % 2, 0);
}

TEST(Manifold, CutsNonManifoldInputAndCloses) {
  for (const auto& [name, mesh] : test::AllGeneratedMeshes()) {
    SCOPED_TRACE(name);
    // Callers remove faces with a repeated vertex first.
    std::vector<uint32_t> identity(mesh.num_vertices());
    std::iota(identity.begin(), identity.end(), 0u);
    Mesh clean = mesh;
    clean.indices = SetDegenerateApart(mesh.indices, identity).faces;
    ExpectManifoldOf(clean);
  }
}

TEST(Manifold, SplitsAFinIntoCopies) {
  const Mesh fin = test::FinEdge(3);  // three triangles on one edge
  ManifoldMesh m = CutToManifold(fin.num_vertices(), std::vector<VertexId>(fin.indices.begin(), fin.indices.end()));
  EXPECT_GT(m.num_real_vertices, fin.num_vertices()) << "the shared edge's vertices are copied";
  ExpectManifoldOf(fin);
}

// ------------------------------------------------------------ topology

// Connectivity and topology coded and decoded without geometry: the decoder
// rebuilds the encoder's layout exactly (welded ids, glue of the vertex
// copies, loose vertices, degenerate faces, decoded faces). Input vertices
// are their own welded ids here (the encoder welds equal positions first).
TEST(Topology, DecoderRebuildsTheEncodersLayout) {
  for (const auto& [name, mesh] : test::AllGeneratedMeshes()) {
    SCOPED_TRACE(name);
    const uint32_t nv = mesh.num_vertices();
    std::vector<uint32_t> welded_of_input(nv);
    std::iota(welded_of_input.begin(), welded_of_input.end(), 0u);
    const WeldedFaces welded = SetDegenerateApart(mesh.indices, welded_of_input);
    const std::vector<uint32_t>& degenerate = welded.degenerate;
    ManifoldMesh m = CutToManifold(nv, welded.faces);
    for (uint32_t& f : m.source_face) f = welded.input_face[f];
    CloseBoundaries(&m);
    ByteWriter cw, tw;
    TgConnectivity tg;
    ASSERT_TRUE(EncodeTgConnectivity(m, &cw, &tg).ok());
    Layout enc_layout;
    std::vector<uint32_t> vertex_map, face_map, welded_input_of;
    TopologyEncoderInput in{&tg, &m.source, &welded_of_input, nv, &mesh.indices, &m.source_face, &degenerate};
    ASSERT_TRUE(EncodeTopology(in, &tw, &enc_layout, &vertex_map, &face_map, &welded_input_of).ok());

    ByteReader cr(cw.bytes().data(), cw.size(), "connectivity");
    TgConnectivity dtg;
    ASSERT_TRUE(DecodeTgConnectivity(&cr, &dtg).ok());
    EXPECT_EQ(dtg.faces, tg.faces);
    EXPECT_EQ(dtg.num_splits, tg.num_splits);
    EXPECT_EQ(dtg.num_merges, tg.num_merges);
    ByteReader tr(tw.bytes().data(), tw.size(), "topology");
    Layout dec;
    ASSERT_TRUE(DecodeTopology(&tr, dtg, mesh.num_vertices(), mesh.num_faces(), enc_layout.num_welded, &dec).ok());
    EXPECT_EQ(tr.remaining(), 0u);
    EXPECT_EQ(dec.num_welded, enc_layout.num_welded);
    EXPECT_EQ(dec.num_loose, enc_layout.num_loose);
    EXPECT_EQ(dec.num_glued, enc_layout.num_glued);
    EXPECT_EQ(dec.num_degenerate, uint32_t(degenerate.size()));
    EXPECT_EQ(dec.welded_of, enc_layout.welded_of);
    EXPECT_EQ(dec.first_output, enc_layout.first_output);
    EXPECT_EQ(dec.output_faces, enc_layout.output_faces);
    EXPECT_EQ(dec.welded_faces, enc_layout.welded_faces);
    // The decoded faces are the input's through the maps (orientation kept).
    ASSERT_EQ(face_map.size(), mesh.num_faces());
    for (uint32_t f = 0; f < face_map.size(); ++f) {
      std::array<uint32_t, 3> got, want;
      for (int k = 0; k < 3; ++k) {
        got[k] = vertex_map[dec.output_faces[3 * f + k]];
        want[k] = mesh.indices[3 * face_map[f] + k];
      }
      // A rotation of the corners is allowed.
      bool same = false;
      for (int r = 0; r < 3 && !same; ++r) same = got[0] == want[r] && got[1] == want[(r + 1) % 3] && got[2] == want[(r + 2) % 3];
      EXPECT_TRUE(same) << "face " << f;
    }
  }
}

// ------------------------------------------------------------ segmentation

// The segmentation's output: every face labelled, every patch a disc once
// cut, cut paths along patch edges and marked on both sides, about the
// requested number of patches.
TEST(Segmentation, PatchesAreCutDiscs) {
  for (const Mesh& m : {test::Torus(40, 20), test::Icosphere(3), test::Concat({test::Torus(24, 12), test::Disc(6, 20)})}) {
    const Surface s = SurfaceOf(m);
    for (uint32_t patches : {1u, 6u, 20u}) {
      SCOPED_TRACE(patches);
      SegmentationOptions o;
      o.patches = patches;
      auto seg = SegmentSurface(s, m.positions, o);
      ASSERT_TRUE(seg.ok()) << seg.status().ToString();
      ASSERT_EQ(seg->face_patch.size(), s.num_faces());
      EXPECT_GE(seg->num_patches, patches);
      EXPECT_LE(seg->num_patches, 4 * patches + 8);
      for (uint32_t l : seg->face_patch) ASSERT_LT(l, seg->num_patches);
      for (CornerId c = 0; c < s.corners.size(); ++c) {
        if (!seg->cut[c]) continue;
        const CornerId o2 = s.opposite[c];
        ASSERT_NE(o2, kInvalidId);
        EXPECT_TRUE(seg->cut[o2]) << "a cut is marked on both sides";
        EXPECT_EQ(seg->face_patch[FaceOf(c)], seg->face_patch[FaceOf(o2)]) << "cuts are inside a patch";
      }
      const auto faces = FacesByPatch(seg->face_patch, seg->num_patches);
      for (uint32_t p = 0; p < seg->num_patches; ++p) {
        ASSERT_FALSE(faces[p].empty()) << "patch " << p << " is empty";
        const PatchDisc d = BuildPatchDisc(s, seg->face_patch, p, faces[p], seg->cut);
        EXPECT_TRUE(d.is_disc()) << "patch " << p << ": euler " << d.euler << ", " << d.loops.size() << " loops";
        // Replaying the coded cut paths gives the same cuts.
        std::vector<uint8_t> replay(s.corners.size(), 0);
        for (const auto& path : seg->cut_paths[p]) EXPECT_TRUE(CutPath(s, seg->face_patch, p, path, &replay));
        for (FaceId f : faces[p]) {
          for (int k = 0; k < 3; ++k) EXPECT_EQ(replay[3 * f + k], seg->cut[3 * f + k]);
        }
      }
    }
  }
}

// ParameterizePatches works on the largest patches first but reports the
// lowest failing patch, as the spec's decoding rules say: here patch 0
// (two faces apart) and patch 1 (the rest of a closed sphere, an annulus)
// are both no discs, and patch 1, the larger, runs first.
TEST(PatchDisc, TheLowestFailingPatchIsReported) {
  const Mesh m = test::Icosphere(2);
  Patches P;
  P.surface = SurfaceOf(m);
  P.num_patches = 3;
  P.grid = 6;
  P.face_patch.assign(P.surface.num_faces(), 1);
  P.face_patch[0] = 0;
  P.face_patch[P.surface.num_faces() - 1] = 0;
  P.face_patch[P.surface.num_faces() / 2] = 2;  // a one-face patch: a disc
  P.cut.assign(P.surface.corners.size(), 0);
  PatchMaps maps;
  const Status st = ParameterizePatches(P, FacesByPatch(P.face_patch, P.num_patches), &maps);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.code(), StatusCode::kCorrupt);
  EXPECT_NE(st.message().find("patch 0 "), std::string::npos) << st.ToString();
}

// ------------------------------------------------------------ control images

// A smooth 3-plane image round-trips through every layer prefix, the error
// falls with each layer, and the last layer at a generous rate is within a
// few units of the samples.
TEST(ControlImage, LayersRoundTripAndRefine) {
  const GridLayout g = MakeLayout(7, 10);
  const ImageShape shape{g.width(), g.height(), 3, kSampleBits};
  std::vector<std::vector<int32_t>> grids(7, std::vector<int32_t>(10 * 10 * 3));
  for (size_t p = 0; p < grids.size(); ++p) {
    for (size_t i = 0; i < grids[p].size(); ++i) {
      const double x = double(i / 3 % 10), y = double(i / 30);
      grids[p][i] = int32_t(32768 + 9000 * std::sin(0.3 * x + 0.2 * double(p)) * std::cos(0.25 * y + double(i % 3)));
    }
  }
  const std::vector<int32_t> image = ToImage(g, grids);
  for (size_t p = 0; p < grids.size(); ++p) EXPECT_EQ(FromImage(g, image, uint32_t(p)), grids[p]);
  auto enc = EncodeJ2k(image, shape, {150, 500, 2000, 40000}, 5);
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_GE(enc->layer_end.size(), 3u);
  // Bare: the stream leaves out SOC, SIZ, COD, QCD, SOT and SOD, which
  // J2kBareHeader rebuilds byte for byte (else the encoder would have kept
  // them).
  ASSERT_TRUE(enc->compact && enc->bare) << "OpenJPEG's header is no longer the one J2kBareHeader writes";
  EXPECT_EQ(enc->coded_layers, 4u);
  EXPECT_EQ(enc->header, J2kBareHeader(shape, enc->coded_layers, enc->levels));
  // The spec's bytes, written out for an 80 x 80 image, 4 layers, 4 levels
  // (as OpenJPEG 2.5 writes them): SOC, SIZ, COD (65 bytes), QCD (31), SOT
  // and SOD (14).
  auto hex = [](const char* h) {
    std::vector<uint8_t> v;
    for (const char* c = h; *c; c += 2) v.push_back(uint8_t(std::stoul(std::string(c, 2), nullptr, 16)));
    return v;
  };
  const std::vector<uint8_t> main = hex(
      "ff4fff51002f0000000000500000005000000000000000000000005000000050000000000000000000030f01010f01010f0101"
      "ff52000c00000004000404040000");
  const std::vector<uint8_t> qcd = hex("ff5c001d42af20af00af00aee0a750a750a76890059005904797d397d39762");
  const std::vector<uint8_t> tile_part = hex("ff90000a0000000000000001ff93");
  EXPECT_EQ(J2kMainHeader(ImageShape{80, 80, 3, 16}, 4, 4), main);
  EXPECT_EQ(J2kQuantization(16, 4), qcd);
  std::vector<uint8_t> bare = main;
  bare.insert(bare.end(), qcd.begin(), qcd.end());
  bare.insert(bare.end(), tile_part.begin(), tile_part.end());
  EXPECT_EQ(J2kBareHeader(ImageShape{80, 80, 3, 16}, 4, 4), bare);
  EXPECT_FALSE(CheckJ2kHeader(enc->bytes.data(), enc->bytes.size(), shape).ok());
  std::vector<uint8_t> whole = enc->header;
  whole.insert(whole.end(), enc->bytes.begin(), enc->bytes.end());
  EXPECT_TRUE(CheckJ2kHeader(whole.data(), whole.size(), shape).ok());
  double prev = 1e300, first = 0;
  for (size_t k = 0; k < enc->layer_end.size(); ++k) {
    auto dec = DecodeJ2k(enc->bytes.data(), enc->layer_end[k], shape, enc->header);
    ASSERT_TRUE(dec.ok()) << "layer " << k << ": " << dec.status().ToString();
    double se = 0, worst = 0;
    for (size_t i = 0; i < image.size(); ++i) {
      const double e = double((*dec)[i] - image[i]);
      se += e * e;
      worst = std::max(worst, std::abs(e));
    }
    const double mse = se / double(image.size());
    EXPECT_LE(mse, prev) << "layer " << k;
    prev = mse;
    if (k == 0) first = mse;
    if (k + 1 == enc->layer_end.size()) {
      EXPECT_LT(mse, first / 10) << "the layers refine";
      EXPECT_LE(worst, 8.0) << "the last layer is near-lossless";
    }
  }
  // Another shape is refused before decoding.
  ImageShape other = shape;
  other.height += 1;
  EXPECT_EQ(DecodeJ2k(enc->bytes.data(), enc->bytes.size(), other, enc->header).status().code(),
            StatusCode::kCorrupt);
}

// J2kQuantization is OpenJPEG's QCD at every level count, those past the
// norm table's last columns (details from 9 levels, LL from 10) among
// them: the encoder keeps the stream bare from 0 to 10 levels, and each
// decodes.
TEST(ControlImage, BareHeaderAtEveryLevelCount) {
  for (int resolutions = 1; resolutions <= 11; ++resolutions) {
    SCOPED_TRACE(resolutions);
    const uint32_t side = std::max(8u, 1u << (resolutions - 1));
    const ImageShape shape{side, side + 3, 1, 16};
    std::vector<int32_t> image(size_t(shape.width) * shape.height);
    for (size_t i = 0; i < image.size(); ++i) {
      image[i] = int32_t(32768 + 20000 * std::sin(0.05 * double(i % side)) * std::cos(0.07 * double(i / side)));
    }
    auto enc = EncodeJ2k(image, shape, {200, 800}, resolutions);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    EXPECT_TRUE(enc->bare) << "OpenJPEG's QCD differs from J2kQuantization's";
    uint32_t levels = 0;
    while (levels + 1 < uint32_t(resolutions) && (shape.height >> (levels + 1)) != 0) ++levels;
    EXPECT_EQ(enc->levels, levels);
    auto dec = DecodeJ2k(enc->bytes.data(), enc->bytes.size(), shape, enc->header);
    ASSERT_TRUE(dec.ok()) << dec.status().ToString();
  }
}

// The forms EncodeJ2k falls back to with another OpenJPEG (compact, then
// whole) each leave out what they say, keep every layer decodable and meet
// the targets from below (the whole and compact ones 14 bytes above, SOT
// and SOD, which OpenJPEG's budgets leave out).
TEST(ControlImage, EveryFormDecodes) {
  const ImageShape shape{60, 40, 3, 16};
  std::vector<int32_t> image(size_t(shape.width) * shape.height * 3);
  for (size_t i = 0; i < image.size(); ++i) {
    image[i] = int32_t(32768 + 15000 * std::sin(0.11 * double(i % 60)) * std::cos(0.09 * double(i / 60)));
  }
  const std::vector<uint32_t> targets = {300, 900, 2500};
  struct Case {
    J2kForm form;
    size_t header;  // bytes left out
    bool compact, bare;
  };
  for (const Case& c : {Case{J2kForm::kWhole, 0, false, false}, Case{J2kForm::kCompact, 65, true, false},
                        Case{J2kForm::kBare, 110, true, true}}) {
    SCOPED_TRACE(c.header);
    auto enc = EncodeJ2kAs(image, shape, targets, 5, c.form);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    EXPECT_EQ(enc->header.size(), c.header);
    EXPECT_EQ(enc->compact, c.compact);
    EXPECT_EQ(enc->bare, c.bare);
    EXPECT_EQ(CheckJ2kHeader(enc->bytes.data(), enc->bytes.size(), shape).ok(), c.header == 0)
        << "only a whole codestream starts with SOC and SIZ";
    ASSERT_EQ(enc->layer_end.size(), targets.size());
    EXPECT_LE(enc->layer_end.back(), targets.back() + (c.bare ? 0 : 14));
    EXPECT_GE(enc->layer_end.back(), targets.back() * 0.95);
    double prev = 1e300;
    for (uint32_t end : enc->layer_end) {
      auto dec = DecodeJ2k(enc->bytes.data(), end, shape, enc->header);
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      double se = 0;
      for (size_t i = 0; i < image.size(); ++i) se += double((*dec)[i] - image[i]) * double((*dec)[i] - image[i]);
      EXPECT_LT(se, prev);
      prev = se;
    }
  }
}

// ------------------------------------------------------------ section headers

template <typename H, typename... Args>
void ExpectEveryPrefixFails(const std::vector<uint8_t>& bytes, Args... args) {
  for (size_t n = 0; n < bytes.size(); ++n) {
    ByteReader r(bytes.data(), n, "test");
    H h;
    EXPECT_FALSE(h.Read(&r, args...).ok()) << n << " of " << bytes.size();
  }
}

TEST(SectionHeaders, WriteReadRoundTripAndLimits) {
  {
    ConnectivityHeader h{100, 2, 196, 1}, back;
    ByteWriter w;
    h.Write(&w);
    ByteReader r(w.bytes().data(), w.size());
    ASSERT_TRUE(back.Read(&r).ok());
    EXPECT_EQ(back.num_vertices, 100u);
    EXPECT_EQ(back.num_faces, 196u);
    EXPECT_EQ(r.remaining(), 0u);
    ExpectEveryPrefixFails<ConnectivityHeader>(w.bytes());
    ConnectivityHeader few{100, 2, 10, 1};  // too few faces for the vertices
    ByteWriter w2;
    few.Write(&w2);
    ByteReader r2(w2.bytes().data(), w2.size());
    EXPECT_EQ(back.Read(&r2).code(), StatusCode::kCorrupt);
  }
  {
    TopologyHeader h{3, 4, 5}, back;
    ByteWriter w;
    h.Write(&w);
    ByteReader r(w.bytes().data(), w.size());
    ASSERT_TRUE(back.Read(&r, 10, 10, 10).ok());
    EXPECT_EQ(back.num_loose, 4u);
    ByteReader r2(w.bytes().data(), w.size());
    EXPECT_EQ(back.Read(&r2, 10, 3, 10).code(), StatusCode::kLimitExceeded);
    ExpectEveryPrefixFails<TopologyHeader>(w.bytes(), uint64_t(10), uint64_t(10), uint64_t(10));
  }
  {
    PatchesHeader h{12, 2, 24, 2}, back;
    ByteWriter w;
    h.Write(&w);
    ByteReader r(w.bytes().data(), w.size());
    ASSERT_TRUE(back.Read(&r, 100).ok());
    EXPECT_EQ(back.grid, 24u);
    ByteReader r2(w.bytes().data(), w.size());
    EXPECT_EQ(back.Read(&r2, 11).code(), StatusCode::kLimitExceeded);
    PatchesHeader bad{12, 3, 3, 2};  // grid below degree + 1
    ByteWriter w3;
    bad.Write(&w3);
    ByteReader r3(w3.bytes().data(), w3.size());
    EXPECT_EQ(back.Read(&r3, 100).code(), StatusCode::kCorrupt);
    ExpectEveryPrefixFails<PatchesHeader>(w.bytes(), uint64_t(100));
  }
  {
    ControlHeader h, back;
    h.box.min[0] = -1;
    h.box.range = 2;
    h.box.bits = 8;
    h.residual_range = 0.5f;
    h.corners = {1, 2, 3, 4, 5};
    h.layer_end = {100, 300, 900};
    ByteWriter w;
    h.Write(&w);
    EXPECT_LE(w.size(), ControlHeader::MaxBytes(h.corners.size(), h.layer_end.size()));
    ByteReader r(w.bytes().data(), w.size());
    ASSERT_TRUE(back.Read(&r, 7).ok());
    EXPECT_EQ(back.corners, h.corners);
    EXPECT_EQ(back.layer_end, h.layer_end);
    EXPECT_EQ(back.box.bits, 8);
    EXPECT_EQ(r.remaining(), 0u);
    ExpectEveryPrefixFails<ControlHeader>(w.bytes(), 8);
    ControlHeader down = h;
    down.layer_end = {300, 100};  // decreasing
    ByteWriter w2;
    down.Write(&w2);
    ByteReader r2(w2.bytes().data(), w2.size());
    EXPECT_EQ(back.Read(&r2, 8).code(), StatusCode::kCorrupt);
    // A compact codestream (1.8): its two bytes round-trip; a 1.7 stream
    // may not have one; zero layers is corrupt.
    ControlHeader c = h;
    c.compact = true;
    c.coded_layers = 3;
    c.levels = 4;
    ByteWriter w3;
    c.Write(&w3);
    EXPECT_EQ(w3.size(), w.size() + 2);
    EXPECT_LE(w3.size(), ControlHeader::MaxBytes(h.corners.size(), h.layer_end.size()));
    ByteReader r3(w3.bytes().data(), w3.size());
    ASSERT_TRUE(back.Read(&r3, 8).ok());
    EXPECT_TRUE(back.compact);
    EXPECT_EQ(back.coded_layers, 3);
    EXPECT_EQ(back.levels, 4);
    EXPECT_EQ(back.layer_end, h.layer_end);
    ExpectEveryPrefixFails<ControlHeader>(w3.bytes(), 8);
    ByteReader r4(w3.bytes().data(), w3.size());
    EXPECT_EQ(back.Read(&r4, 7).code(), StatusCode::kCorrupt);
    std::vector<uint8_t> none = w3.bytes();
    none[2] = 0;  // no quality layer
    ByteReader r5(none.data(), none.size());
    EXPECT_EQ(back.Read(&r5, 8).code(), StatusCode::kCorrupt);
    // A bare codestream (1.9, flags 3): a 1.8 stream may not have one.
    ControlHeader b = c;
    b.bare = true;
    ByteWriter w6;
    b.Write(&w6);
    EXPECT_EQ(w6.size(), w3.size());
    EXPECT_EQ(w6.bytes()[0], 3);
    ByteReader r6(w6.bytes().data(), w6.size());
    ASSERT_TRUE(back.Read(&r6, 9).ok());
    EXPECT_TRUE(back.compact && back.bare);
    EXPECT_EQ(back.levels, 4);
    ExpectEveryPrefixFails<ControlHeader>(w6.bytes(), 9);
    ByteReader r7(w6.bytes().data(), w6.size());
    EXPECT_EQ(back.Read(&r7, 8).code(), StatusCode::kCorrupt);
    std::vector<uint8_t> two = w6.bytes();
    two[0] = 2;  // bit 1 without bit 0: no such layout
    ByteReader r8(two.data(), two.size());
    EXPECT_EQ(back.Read(&r8, 9).code(), StatusCode::kCorrupt);
  }
}

// Corners round-trip, and a value outside the box is CORRUPT.
TEST(SectionHeaders, CornersRoundTrip) {
  std::mt19937 rng(5);
  for (int bits : {1, 8, 16}) {
    std::vector<std::vector<int32_t>> q(9, std::vector<int32_t>(12));
    for (auto& p : q) {
      for (int32_t& v : p) v = int32_t(rng() % (1u << bits));
    }
    const std::vector<uint8_t> payload = EncodeCorners(q, bits);
    std::vector<std::vector<int32_t>> back;
    ASSERT_TRUE(DecodeCorners(payload, 9, bits, &back).ok());
    EXPECT_EQ(back, q);
    if (bits > 1) {
      // Read as 1-bit corners, the values are outside their box.
      EXPECT_EQ(DecodeCorners(payload, 9, 1, &back).code(), StatusCode::kCorrupt);
    }
  }
}

}  // namespace
}  // namespace splinemesh
