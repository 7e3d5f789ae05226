// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Mode and rate choice: --bytes/--bpv, --max-error and --mode auto do what
// geometry_choice.h says, measured with the project's metrics.
#include "geometry_choice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_meshes.h"

namespace splinemesh {
namespace {

Mesh TestMesh() { return test::Torus(64, 32); }

EncodeOptions Base(GeometryMode mode) {
  EncodeOptions o;
  o.mode = mode;
  o.patches = 12;
  o.grid = 12;
  return o;
}

double Hausdorff(const Mesh& ref, const Mesh& test) {
  auto d = MeasureDistortion(ref, test);
  EXPECT_TRUE(d.ok());
  return d.ok() ? d->hausdorff : 1e30;
}

double NormalDeviation(const Mesh& ref, const Mesh& test) {
  auto d = MeasureDistortion(ref, test);
  EXPECT_TRUE(d.ok());
  return d.ok() ? d->normal_deviation : 1e30;
}

// geometry_choice.cc's visual guard: more than 1.25 times and 1 degree.
bool VisiblyNoisier(double a, double b) { return a > 1.25 * b && a > b + 1.0; }

TEST(GeometryChoice, TgAtRateTakesTheLargestQpThatFits) {
  const Mesh m = TestMesh();
  EncodeOptions o = Base(GeometryMode::kTg);
  o.target_bytes = 3000;
  auto c = ChooseAndEncode(m, o, GeometryGoal());
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_LE(c->encoded.bytes.size(), 3000u);
  const int qp = c->options.position_bits;
  ASSERT_LT(qp, 16);
  EncodeOptions next = Base(GeometryMode::kTg);
  next.position_bits = qp + 1;
  next.tangent_ratio = c->options.tangent_ratio;  // the grid or local frames, as chosen
  auto bigger = Encode(m, next);
  ASSERT_TRUE(bigger.ok());
  EXPECT_GT(bigger->bytes.size(), 3000u) << "qp " << qp + 1 << " would have fit too";
}

// A rate the mode cannot use is said, not silently missed.
TEST(GeometryChoice, RatesBeyondTheModeGetAWarning) {
  const Mesh m = TestMesh();
  for (GeometryMode mode : {GeometryMode::kBspline, GeometryMode::kTg}) {
    EncodeOptions o = Base(mode);
    o.target_bpv = 400;  // far past the bspline floor and past tg at qp 16
    auto c = ChooseAndEncode(m, o, GeometryGoal());
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    EXPECT_LT(c->encoded.bytes.size(), TargetBytes(o, m.num_vertices()));
    EXPECT_NE(c->warning.find("below the target"), std::string::npos) << c->warning;
    o.target_bpv = 0;
    o.target_bytes = 3000;
    auto fits = ChooseAndEncode(m, o, GeometryGoal());
    ASSERT_TRUE(fits.ok()) << fits.status().ToString();
    EXPECT_EQ(fits->warning, "") << "3000 bytes is within reach";
  }
}

// The layout search keeps the automatic layout's stream unless another
// layout has a lower error at the same rate, and says what it tried.
TEST(GeometryChoice, LayoutSearchIsNeverWorseAtTheRate) {
  const Mesh m = TestMesh();
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;  // automatic patches and grid
  o.target_bytes = 2500;
  GeometryGoal plain;
  plain.search_layouts = false;
  plain.measure = true;
  GeometryGoal search = plain;
  search.search_layouts = true;
  auto a = ChooseAndEncode(m, o, plain);
  auto b = ChooseAndEncode(m, o, search);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().ToString() << " / " << b.status().ToString();
  EXPECT_LE(b->encoded.bytes.size(), 2500u);
  // The search ranks layouts with sparser sampling (2 per vertex), which can
  // misorder two layouts whose errors are within a few percent.
  EXPECT_LE(b->distortion.back().hausdorff, a->distortion.back().hausdorff * 1.05);
  EXPECT_NE(b->reason.find("layouts"), std::string::npos) << b->reason;
  EXPECT_EQ(a->reason.find("layouts"), std::string::npos) << a->reason;
  // An explicit layout is not searched.
  o.patches = 4;
  o.grid = 10;
  auto c = ChooseAndEncode(m, o, search);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->encoded.stats.bspline.patches, 4u) << c->reason << " grid " << c->encoded.stats.bspline.grid;
  EXPECT_EQ(c->reason.find("layouts"), std::string::npos);
}

// Below the size at which the automatic layout's connectivity and patches
// fit, mode bspline falls back to fewer, smaller patches instead of failing
// (and auto then has a bspline stream to weigh against tg's).
TEST(GeometryChoice, SmallerLayoutsWhereTheAutomaticOneDoesNotFit) {
  const Mesh m = test::Torus(160, 80);  // 12,800 vertices: 21 automatic patches
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;  // automatic patches and grid
  o.target_bytes = 1;
  auto none = Encode(m, o);  // the codec alone: no fallback
  ASSERT_FALSE(none.ok());
  const std::string& message = none.status().message();
  const size_t at = message.find("at least ");
  ASSERT_NE(at, std::string::npos) << message;
  const uint64_t minimum = std::stoull(message.substr(at + 9));
  o.target_bytes = minimum * 9 / 10;
  GeometryGoal goal;
  goal.measure = true;
  auto c = ChooseAndEncode(m, o, goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_LE(c->encoded.bytes.size(), o.target_bytes);
  EXPECT_LT(c->encoded.stats.bspline.patches, 21u);
  EXPECT_NE(c->reason.find("does not fit"), std::string::npos) << c->reason;
  // Auto weighs that stream against tg's, each described with its size.
  EncodeOptions a;
  a.target_bytes = o.target_bytes;
  GeometryGoal auto_goal;
  auto_goal.auto_mode = true;
  auto both = ChooseAndEncode(m, a, auto_goal);
  ASSERT_TRUE(both.ok()) << both.status().ToString();
  EXPECT_NE(both->reason.find(" / bspline "), std::string::npos) << both->reason;
  EXPECT_EQ(both->reason.find(" 0 bytes"), std::string::npos) << both->reason;
}

// --layer-error: each control layer ends where its error bound is met (the
// last the smallest stream within its bound), and bad requests say why.
TEST(GeometryChoice, LayersEndAtTheirErrorBounds) {
  const Mesh m = TestMesh();
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  GeometryGoal goal;
  goal.layer_errors = {0.03, 0.012, 0.005};
  auto c = ChooseAndEncode(m, o, goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->encoded.layer_prefix.size(), 3u) << c->reason;
  ASSERT_EQ(c->distortion.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_LE(c->distortion[k].hausdorff, goal.layer_errors[k]) << "layer " << k + 1 << ": " << c->reason;
    if (k > 0) {
      EXPECT_GT(c->encoded.layer_prefix[k], c->encoded.layer_prefix[k - 1]);
    }
  }
  EXPECT_NE(c->reason.find("layers by error"), std::string::npos) << c->reason;
  // Each layer is no larger than it needs: the same layout's smallest
  // stream within the last bound is the whole stream.
  GeometryGoal within;
  within.max_error = 0.005;
  within.no_refine = true;
  auto w = ChooseAndEncode(m, o, within);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_LE(c->encoded.bytes.size(), w->encoded.bytes.size() + 64);
  auto fails = [&](EncodeOptions bad_o, GeometryGoal bad_goal, const char* message) {
    auto r = ChooseAndEncode(m, bad_o, bad_goal);
    ASSERT_FALSE(r.ok()) << message;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(message), std::string::npos) << r.status().message();
  };
  GeometryGoal rising = goal;
  rising.layer_errors = {0.01, 0.02};
  fails(o, rising, "must decrease");
  EncodeOptions with_rate = o;
  with_rate.target_bpv = 4;
  fails(with_rate, goal, "leave out --bytes");
  EncodeOptions tg = o;
  tg.mode = GeometryMode::kTg;
  fails(tg, goal, "add --mode bspline");
}

// A layout the error search probes may have no patch at all (the paper's
// 24 x 24 grid on a 288-vertex torus: every component goes to mode tg); its
// probe has no layers to bracket and is passed over (it read past the end
// of its layer list before).
TEST(GeometryChoice, ErrorSearchPassesOverLayoutsWithoutPatches) {
  const Mesh m = test::Torus(24, 12);
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  GeometryGoal goal;
  goal.max_error = 0.02;
  auto c = ChooseAndEncode(m, o, goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_GT(c->encoded.stats.bspline.patches, 0u);
  EXPECT_LE(Hausdorff(m, c->decoded), 0.02);
}

// When only tg fits, auto's reason describes the tg stream it kept (it
// once read the trial after moving it: "0 bytes").
TEST(GeometryChoice, AutoDescribesTheStreamItKeeps) {
  const Mesh m = TestMesh();
  EncodeOptions o;
  o.target_bytes = 200;  // tg's qp 1 fits, no bspline layout does
  GeometryGoal goal;
  goal.auto_mode = true;
  auto c = ChooseAndEncode(m, o, goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->options.mode, GeometryMode::kTg) << c->reason;
  const std::string described = "tg qp " + std::to_string(c->options.position_bits) + " " +
                                std::to_string(c->encoded.bytes.size()) + " bytes, ";
  EXPECT_NE(c->reason.find(described), std::string::npos) << c->reason;
  EXPECT_NE(c->reason.find("(bspline: "), std::string::npos) << c->reason;
}

TEST(GeometryChoice, TgAtErrorTakesTheSmallestQpWithin) {
  const Mesh m = TestMesh();
  GeometryGoal goal;
  goal.max_error = 0.002;
  auto c = ChooseAndEncode(m, Base(GeometryMode::kTg), goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_LE(Hausdorff(m, c->decoded), 0.002);
  const int qp = c->options.position_bits;
  ASSERT_GT(qp, 1);
  EncodeOptions prev = Base(GeometryMode::kTg);
  prev.position_bits = qp - 1;
  auto smaller = Encode(m, prev);
  ASSERT_TRUE(smaller.ok());
  auto dec = Decode(smaller->bytes.data(), smaller->bytes.size());
  ASSERT_TRUE(dec.ok());
  EXPECT_GT(Hausdorff(m, *dec), 0.002) << "qp " << qp - 1 << " was within the bound too";
}

TEST(GeometryChoice, BsplineAtErrorIsWithinTheBoundAndNotFarAbove) {
  const Mesh m = TestMesh();
  GeometryGoal goal;
  goal.max_error = 0.01;
  goal.measure = true;
  auto c = ChooseAndEncode(m, Base(GeometryMode::kBspline), goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->options.mode, GeometryMode::kBspline);
  EXPECT_LE(Hausdorff(m, c->decoded), 0.01);
  // Measured per layer, and the decoded mesh is the stream's.
  ASSERT_EQ(c->distortion.size(), c->encoded.layer_positions.size());
  EXPECT_LE(c->distortion.back().hausdorff, 0.01);
  auto dec = Decode(c->encoded.bytes.data(), c->encoded.bytes.size());
  ASSERT_TRUE(dec.ok());
  EXPECT_EQ(dec->positions, c->decoded.positions);
  // A stream 15% smaller misses the bound (the search stops within ~3%;
  // the J2K rate allocation is not exactly monotone, hence the margin).
  EncodeOptions smaller = Base(GeometryMode::kBspline);
  smaller.target_bytes = uint64_t(0.85 * double(c->encoded.bytes.size()));
  auto s = Encode(m, smaller);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  auto sd = Decode(s->bytes.data(), s->bytes.size());
  ASSERT_TRUE(sd.ok());
  EXPECT_GT(Hausdorff(m, *sd), 0.01);
}

// Near-lossless: every vertex within the error of N-bit quantization, in
// mode bspline (refinement with equal steps) as in mode tg, and auto keeps
// the smaller stream, so never more bytes than tg at qp N.
TEST(GeometryChoice, NearLosslessBoundsEveryVertex) {
  const Mesh m = TestMesh();
  const double diag = ScaleOf(m).diagonal;
  for (int qp : {8, 12}) {
    SCOPED_TRACE("qp " + std::to_string(qp));
    const double bound = QuantizationError(m, qp) * diag;
    GeometryGoal goal;
    goal.near_lossless_qp = qp;
    EncodeOptions tg_qp = Base(GeometryMode::kTg);
    tg_qp.position_bits = qp;
    auto tg = Encode(m, tg_qp);
    ASSERT_TRUE(tg.ok());
    for (GeometryMode mode : {GeometryMode::kBspline, GeometryMode::kTg}) {
      auto c = ChooseAndEncode(m, Base(mode), goal);
      ASSERT_TRUE(c.ok()) << c.status().ToString();
      EXPECT_EQ(c->encoded.stats.mode, mode);
      double worst = 0;
      for (size_t v = 0; v < c->encoded.vertex_map.size(); ++v) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
          const double d = double(c->decoded.positions[3 * v + k]) -
                           double(m.positions[3 * size_t(c->encoded.vertex_map[v]) + k]);
          d2 += d * d;
        }
        worst = std::max(worst, std::sqrt(d2));
      }
      EXPECT_LE(worst, bound) << GeometryModeName(mode);
      if (mode == GeometryMode::kBspline) {
        EXPECT_GT(c->encoded.stats.bspline.refine_layers, 0u);
      }
    }
    GeometryGoal auto_goal = goal;
    auto_goal.auto_mode = true;
    auto a = ChooseAndEncode(m, Base(GeometryMode::kTg), auto_goal);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    EXPECT_LE(a->encoded.bytes.size(), tg->bytes.size());
  }
}

TEST(GeometryChoice, UnreachableGoalsSaySo) {
  const Mesh m = TestMesh();
  GeometryGoal goal;
  goal.max_error = 1e-5;  // below the floor of the surfaces
  goal.no_refine = true;
  auto c = ChooseAndEncode(m, Base(GeometryMode::kBspline), goal);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(c.status().message().find("reaches"), std::string::npos) << c.status().message();
  // Refinement layers remove the floor.
  goal.no_refine = false;
  auto r = ChooseAndEncode(m, Base(GeometryMode::kBspline), goal);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(r->encoded.stats.bspline.refine_layers, 0u);
  EXPECT_LE(Hausdorff(m, r->decoded), 1e-5);
  EncodeOptions tiny = Base(GeometryMode::kTg);
  tiny.target_bytes = 10;
  auto t = ChooseAndEncode(m, tiny, GeometryGoal());
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("at least"), std::string::npos) << t.status().message();
  EncodeOptions both = Base(GeometryMode::kTg);
  both.target_bytes = 1000;
  GeometryGoal err;
  err.max_error = 0.01;
  EXPECT_FALSE(ChooseAndEncode(m, both, err).ok());
}

TEST(GeometryChoice, AutoPicksTheLowerErrorAtTheRate) {
  const Mesh m = TestMesh();
  for (uint64_t bytes : {1500u, 20000u}) {
    EncodeOptions o = Base(GeometryMode::kTg);
    o.target_bytes = bytes;
    GeometryGoal goal;
    goal.auto_mode = true;
    auto c = ChooseAndEncode(m, o, goal);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    // The other mode at the same rate is no better.
    EncodeOptions other = o;
    other.mode = c->options.mode == GeometryMode::kTg ? GeometryMode::kBspline : GeometryMode::kTg;
    auto alt = ChooseAndEncode(m, other, GeometryGoal());
    if (alt.ok()) {
      // Lower error, unless the other is visibly noisier; never visibly
      // noisier than the other.
      const double nc = NormalDeviation(m, c->decoded), na = NormalDeviation(m, alt->decoded);
      if (!VisiblyNoisier(na, nc)) {
        EXPECT_LE(Hausdorff(m, c->decoded), Hausdorff(m, alt->decoded) * (1 + 1e-9))
            << bytes << " bytes: " << c->reason;
      }
      EXPECT_FALSE(VisiblyNoisier(nc, na)) << bytes << " bytes: " << c->reason;
    }
    EXPECT_NE(c->reason.find("normal deviation"), std::string::npos) << c->reason;
    EXPECT_NE(c->reason.find("auto"), std::string::npos);
  }
}

// Points (no faces) at a rate: mode tg's largest qp, as before local
// frames (which need triangles, as does every surface measure).
TEST(GeometryChoice, PointsAtARate) {
  Mesh points = test::Icosphere(3);
  points.indices.clear();
  EncodeOptions o = Base(GeometryMode::kTg);
  o.target_bytes = 1500;
  auto c = ChooseAndEncode(points, o, GeometryGoal());
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_LE(c->encoded.bytes.size(), 1500u);
  EXPECT_EQ(c->options.tangent_ratio, 0);
}

TEST(GeometryChoice, AutoUsesTgForTinyMeshes) {
  const Mesh m = test::Tetrahedron();
  GeometryGoal goal;
  goal.auto_mode = true;
  auto c = ChooseAndEncode(m, Base(GeometryMode::kBspline), goal);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->options.mode, GeometryMode::kTg);
}

}  // namespace
}  // namespace splinemesh
