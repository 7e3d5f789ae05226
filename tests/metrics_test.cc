// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Distortion metrics: exact point-triangle distances, and surface distances
// on meshes whose true distance is known in closed form.
#include "distortion.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace splinemesh {
namespace {

TEST(PointTriangleDistance, RegionsOfTheTriangle) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
  const double inside[3] = {0.25, 0.25, 2};
  EXPECT_DOUBLE_EQ(PointTriangleDistance(inside, a, b, c), 2.0);
  const double past_vertex[3] = {-3, -4, 0};
  EXPECT_DOUBLE_EQ(PointTriangleDistance(past_vertex, a, b, c), 5.0);
  const double past_edge[3] = {0.5, -1, 1};  // closest point (0.5, 0, 0)
  EXPECT_DOUBLE_EQ(PointTriangleDistance(past_edge, a, b, c), std::sqrt(2.0));
  const double past_hypotenuse[3] = {1, 1, 0};  // closest (0.5, 0.5, 0)
  EXPECT_NEAR(PointTriangleDistance(past_hypotenuse, a, b, c), std::sqrt(0.5), 1e-15);
  const double on_it[3] = {0.1, 0.2, 0};
  EXPECT_NEAR(PointTriangleDistance(on_it, a, b, c), 0.0, 1e-15);
}

TEST(Distortion, IdenticalMeshesAreZero) {
  Mesh m = test::Icosphere(3);
  auto d = MeasureDistortion(m, m);
  ASSERT_TRUE(d.ok()) << d.status().message();
  // Exact up to the rounding of the distance computation itself.
  EXPECT_LT(d->hausdorff, 1e-12);
  EXPECT_LT(d->rms, 1e-12);
  EXPECT_GT(d->psnr, 200);
  EXPECT_NEAR(d->normal_angle, 0.0, 1e-5);
}

// The normal deviation sees noise that the distances barely see, and
// needs no vertex correspondence: a sphere grown by h is as far from the
// original as one whose vertices are pushed in or out by h at random, but
// only the second one's shading changes.
TEST(Distortion, NormalDeviationSeesNoiseNotOffsets) {
  const Mesh m = test::Icosphere(4);
  auto same = MeasureDistortion(m, m);
  ASSERT_TRUE(same.ok());
  EXPECT_LT(same->normal_deviation, 1e-3);
  const double h = 0.004;  // about a twentieth of an edge
  Mesh grown = m, noisy = m;
  uint32_t state = 12345;
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    state = state * 1664525u + 1013904223u;
    const double sign = (state >> 16) & 1 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) {
      const double x = m.positions[3 * v + k];
      grown.positions[3 * v + k] = float(x * (1 + h));
      noisy.positions[3 * v + k] = float(x * (1 + sign * h));
    }
  }
  auto g = MeasureDistortion(m, grown), n = MeasureDistortion(m, noisy);
  ASSERT_TRUE(g.ok() && n.ok());
  EXPECT_NEAR(g->hausdorff, n->hausdorff, 0.5 * g->hausdorff) << "the same distance error";
  EXPECT_LT(g->normal_deviation, 0.05);
  EXPECT_GT(n->normal_deviation, 1.0);
  EXPECT_GT(n->normal_deviation, 20 * g->normal_deviation);
  // Renumbered vertices (no map) measure the same.
  Mesh reversed = noisy;
  const uint32_t nv = m.num_vertices();
  for (uint32_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) reversed.positions[3 * v + k] = noisy.positions[3 * (nv - 1 - v) + k];
  }
  for (uint32_t& i : reversed.indices) i = nv - 1 - i;
  // ... and faces in reverse order.
  const size_t nf = reversed.indices.size() / 3;
  for (size_t f = 0; f < nf / 2; ++f) {
    for (int k = 0; k < 3; ++k) std::swap(reversed.indices[3 * f + k], reversed.indices[3 * (nf - 1 - f) + k]);
  }
  auto r = MeasureDistortion(m, reversed);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->normal_deviation, n->normal_deviation, 1e-6);
}

// The normal angle pairs vertices through the vertex map: a mesh with its
// vertices renumbered (as every codec here does) is the same surface.
TEST(Distortion, NormalAngleFollowsTheVertexMap) {
  const Mesh m = test::Icosphere(3);
  const uint32_t n = m.num_vertices();
  std::vector<uint32_t> map(n);  // permuted vertex i is original vertex map[i]
  for (uint32_t i = 0; i < n; ++i) map[i] = (i * 37 + 11) % n;
  ASSERT_EQ(std::gcd(37u, n), 1u);
  std::vector<uint32_t> inverse(n);
  for (uint32_t i = 0; i < n; ++i) inverse[map[i]] = i;
  Mesh p;
  p.positions.resize(m.positions.size());
  for (uint32_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) p.positions[3 * i + k] = m.positions[3 * map[i] + k];
  }
  for (uint32_t v : m.indices) p.indices.push_back(inverse[v]);
  auto by_index = MeasureDistortion(m, p);
  ASSERT_TRUE(by_index.ok());
  EXPECT_GT(by_index->normal_angle, 30.0) << "unrelated vertices paired by index";
  DistortionOptions o;
  o.vertex_map = &map;
  auto mapped = MeasureDistortion(m, p, o);
  ASSERT_TRUE(mapped.ok());
  EXPECT_NEAR(mapped->normal_angle, 0.0, 1e-5);
  EXPECT_LT(mapped->hausdorff, 1e-12);
  std::vector<uint32_t> short_map(n - 1);
  o.vertex_map = &short_map;
  EXPECT_FALSE(MeasureDistortion(m, p, o).ok());
}

// The face map only bounds each sample's search: with the true map, a
// wrong one or none, every figure is the same; a map of the wrong size or
// out of range is refused.
TEST(Distortion, FaceMapBoundsTheSearchWithoutChangingAFigure) {
  const Mesh m = test::Icosphere(4);
  const uint32_t nf = m.num_faces();
  // The test mesh: the faces in another order with their corners rotated
  // (as a decoder writes them), every vertex moved a little.
  std::vector<uint32_t> face_map(nf);
  std::iota(face_map.begin(), face_map.end(), 0u);
  std::mt19937 rng(7);
  std::shuffle(face_map.begin(), face_map.end(), rng);
  Mesh p;
  p.positions = m.positions;
  std::uniform_real_distribution<float> noise(-0.01f, 0.01f);
  for (float& x : p.positions) x += noise(rng);
  for (uint32_t j = 0; j < nf; ++j) {
    const uint32_t* t = &m.indices[3 * face_map[j]];
    for (int k = 0; k < 3; ++k) p.indices.push_back(t[(k + j) % 3]);
  }
  DistortionOptions o;
  o.samples = 50000;
  auto plain = MeasureDistortion(m, p, o);
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  ASSERT_GT(plain->hausdorff, 1e-3);
  std::vector<uint32_t> wrong(nf);
  for (uint32_t j = 0; j < nf; ++j) wrong[j] = (face_map[j] + nf / 2) % nf;  // far faces: loose bounds
  for (const std::vector<uint32_t>* map : {&face_map, &wrong}) {
    o.face_map = map;
    auto hinted = MeasureDistortion(m, p, o);
    ASSERT_TRUE(hinted.ok()) << hinted.status().message();
    EXPECT_EQ(hinted->hausdorff, plain->hausdorff);
    EXPECT_EQ(hinted->rms, plain->rms);
    EXPECT_EQ(hinted->mean, plain->mean);
    EXPECT_EQ(hinted->forward.max, plain->forward.max);
    EXPECT_EQ(hinted->backward.max, plain->backward.max);
    EXPECT_NEAR(hinted->normal_deviation, plain->normal_deviation, 1e-9);
  }
  // Axis-aligned triangles far from the origin, next to tilted ones: an
  // axis-aligned triangle's box is as far as the triangle, and the float
  // query point is off by more than a relative margin of the distance. A
  // radius of exactly the coded face's distance missed that face and kept a
  // farther, tilted one (fandisk's flat sides, found by `compare`).
  Mesh flat = test::Grid(40, 40);
  for (size_t i = 2; i < flat.positions.size(); i += 3) flat.positions[i] = 1000;
  Mesh bumpy = flat;
  for (size_t i = 2; i < bumpy.positions.size(); i += 3) bumpy.positions[i] += noise(rng);
  // And two large tilted triangles across it, whose boxes hold every query.
  for (Mesh* m : {&flat, &bumpy}) {
    const uint32_t v = m->num_vertices();
    m->positions.insert(m->positions.end(), {-10, -10, 999, 50, -10, 999, 50, 50, 1001, -10, 50, 1001});
    m->indices.insert(m->indices.end(), {v, v + 1, v + 2, v, v + 2, v + 3});
  }
  std::vector<uint32_t> same(flat.num_faces());
  std::iota(same.begin(), same.end(), 0u);
  o.face_map = nullptr;
  auto flat_plain = MeasureDistortion(flat, bumpy, o);
  o.face_map = &same;
  auto flat_hinted = MeasureDistortion(flat, bumpy, o);
  ASSERT_TRUE(flat_plain.ok() && flat_hinted.ok());
  EXPECT_EQ(flat_hinted->hausdorff, flat_plain->hausdorff);
  EXPECT_EQ(flat_hinted->rms, flat_plain->rms);
  EXPECT_LE(flat_plain->backward.max, 0.0101);  // no sample of bumpy is farther than its bump
  std::vector<uint32_t> short_map(nf - 1), out_of_range(nf, nf);
  o.face_map = &short_map;
  EXPECT_FALSE(MeasureDistortion(m, p, o).ok());
  o.face_map = &out_of_range;
  EXPECT_FALSE(MeasureDistortion(m, p, o).ok());
}

TEST(Distortion, OffsetPlaneGivesTheOffset) {
  // Two parallel unit squares 0.01 apart: every sample is exactly 0.01 away
  // in both directions (no boundary effects since they overlap exactly).
  Mesh a = test::Grid(10, 10);
  for (size_t i = 2; i < a.positions.size(); i += 3) a.positions[i] = 0;
  Mesh b = a;
  for (size_t i = 2; i < b.positions.size(); i += 3) b.positions[i] += 0.01f;
  auto d = MeasureDistortion(a, b);
  ASSERT_TRUE(d.ok()) << d.status().message();
  ASSERT_GT(d->diagonal, 0);
  EXPECT_NEAR(d->forward.max, 0.01, 1e-6);
  EXPECT_NEAR(d->forward.mean, 0.01, 1e-6);
  EXPECT_NEAR(d->backward.rms, 0.01, 1e-6);
  EXPECT_NEAR(d->hausdorff, 0.01 / d->diagonal, 1e-6);
  EXPECT_NEAR(d->psnr, 20 * std::log10(d->diagonal / 0.01), 1e-3);
}

TEST(Distortion, HausdorffIsSymmetric) {
  // The test surface has an extra far-away triangle: the forward distance
  // (reference to test) stays 0, the backward one sees the triangle.
  Mesh a = test::Grid(4, 4);
  for (size_t i = 2; i < a.positions.size(); i += 3) a.positions[i] = 0;
  Mesh b = a;
  uint32_t base = b.num_vertices();
  // 16 to 17 units right of the grid's edge at x = 4.
  for (float p : {20.f, 0.f, 0.f, 21.f, 0.f, 0.f, 20.f, 1.f, 0.f}) b.positions.push_back(p);
  for (uint32_t i = 0; i < 3; ++i) b.indices.push_back(base + i);
  auto d = MeasureDistortion(a, b);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_NEAR(d->forward.max, 0.0, 1e-7);
  EXPECT_NEAR(d->backward.max, 17.0, 1e-4);  // vertex (21,0,0) to the corner (4,0,0)
  EXPECT_NEAR(d->hausdorff * d->diagonal, d->backward.max, 1e-9);
  EXPECT_LT(d->normal_angle, 0);  // vertex counts differ
}

TEST(Distortion, SphereApproximationErrorMatchesGeometry) {
  // An icosphere's vertices lie on the unit sphere; a denser one is a good
  // reference for the sphere. The coarse one's worst point (face centroid)
  // sits 1 - |centroid| inside it.
  Mesh fine = test::Icosphere(6), coarse = test::Icosphere(1);
  auto d = MeasureDistortion(fine, coarse);
  ASSERT_TRUE(d.ok()) << d.status().message();
  // Max sagitta of an icosphere(1) face, from its vertices.
  double worst = 0;
  for (uint32_t f = 0; f < coarse.num_faces(); ++f) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) c[j] += coarse.positions[3 * coarse.indices[3 * f + k] + j] / 3.0;
    worst = std::max(worst, 1 - std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
  }
  EXPECT_NEAR(d->backward.max, worst, 0.05 * worst);
}

TEST(Distortion, UnusedVerticesDoNotCount) {
  // A vertex no triangle uses, far away, changes neither the distance nor
  // the diagonal.
  Mesh a = test::Icosphere(2);
  Mesh b = a;
  for (float p : {50.f, 50.f, 50.f}) b.positions.push_back(p);
  auto plain = MeasureDistortion(a, a);
  auto with_loose = MeasureDistortion(b, b);
  ASSERT_TRUE(plain.ok() && with_loose.ok());
  EXPECT_DOUBLE_EQ(plain->diagonal, with_loose->diagonal);
  EXPECT_LT(with_loose->hausdorff, 1e-12);
  auto across = MeasureDistortion(a, b);
  ASSERT_TRUE(across.ok());
  EXPECT_LT(across->hausdorff, 1e-12);
}

TEST(Distortion, MeanIsAreaWeighted) {
  // Test surface: a unit square whose left half is 16 small triangles at
  // z = 0 and whose right half is 2 large ones at z = 0.1; reference: the
  // plane z = 0 under it. Test-to-reference distances are 0 on the left
  // and 0.1 on the right, so the area-weighted mean is 0.05 and the RMS
  // sqrt(0.005), although most samples fall on the left.
  Mesh ref;
  ref.positions = {-1, -1, 0, 2, -1, 0, 2, 2, 0, -1, 2, 0};
  ref.indices = {0, 1, 2, 0, 2, 3};
  Mesh test;
  auto add = [&](float x, float y, float z) {
    test.positions.insert(test.positions.end(), {x, y, z});
    return test.num_vertices() - 1;
  };
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 2; ++i) {
      const float x = 0.25f * float(i), y = 0.25f * float(j);
      const uint32_t a = add(x, y, 0), b = add(x + 0.25f, y, 0), c = add(x + 0.25f, y + 0.25f, 0),
                     d = add(x, y + 0.25f, 0);
      test.indices.insert(test.indices.end(), {a, b, c, a, c, d});
    }
  }
  const uint32_t a = add(0.5f, 0, 0.1f), b = add(1, 0, 0.1f), c = add(1, 1, 0.1f), d = add(0.5f, 1, 0.1f);
  test.indices.insert(test.indices.end(), {a, b, c, a, c, d});
  DistortionOptions o;
  o.samples = 18;
  auto r = MeasureDistortion(ref, test, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_NEAR(r->backward.mean, 0.05, 1e-6);
  EXPECT_NEAR(r->backward.rms, std::sqrt(0.005), 1e-6);
  EXPECT_NEAR(r->backward.max, 0.1, 1e-6);
}

TEST(Distortion, RejectsBadMeshes) {
  Mesh empty;
  Mesh m = test::Tetrahedron();
  EXPECT_FALSE(MeasureDistortion(empty, m).ok());
  Mesh bad = m;
  bad.indices[0] = 1000;
  EXPECT_FALSE(MeasureDistortion(m, bad).ok());
  // A bad reference too, also when prepared once for several measurements
  // (the error each time; ASan: nothing read past its positions).
  EXPECT_FALSE(MeasureDistortion(bad, m).ok());
  const DistortionReference prepared(bad);
  for (int i = 0; i < 2; ++i) EXPECT_FALSE(MeasureDistortion(prepared, m).ok());
}

// One prepared reference gives what a fresh one does, at every sample
// count, from several threads at once.
TEST(Distortion, PreparedReferenceGivesTheSameFigures) {
  const Mesh m = test::Icosphere(3);
  Mesh moved = m;
  for (size_t i = 0; i < moved.positions.size(); ++i) moved.positions[i] *= 1.0f + 0.001f * float(i % 7);
  const DistortionReference prepared(m);
  std::vector<std::thread> threads;
  std::vector<int> same(8, 0);
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      DistortionOptions o;
      o.samples = 20000 + 10000 * size_t(t % 3);
      auto a = MeasureDistortion(prepared, moved, o);
      auto b = MeasureDistortion(m, moved, o);
      same[size_t(t)] = a.ok() && b.ok() && a->hausdorff == b->hausdorff && a->rms == b->rms &&
                        a->normal_deviation == b->normal_deviation && a->hausdorff > 0;
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < 8; ++t) EXPECT_TRUE(same[size_t(t)]) << "thread " << t;
}

}  // namespace
}  // namespace splinemesh
