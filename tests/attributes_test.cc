// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The attributes section (stream 1.3): every kind round-trips within its
// quantization bound (integers and unquantized floats exactly) in both
// geometry modes, on meshes with seams, several components and
// non-manifold vertices; what is split at a seam stays split; a bspline
// prefix decodes the same attributes as the whole stream; damaged sections
// never crash; the version is checked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "splinemesh/splinemesh.h"
#include "test_meshes.h"

namespace splinemesh {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Smooth per-vertex data from the position (so that prediction has
// something to find), plus a seam-dependent term: vertices that share a
// position but not an index get different texture coordinates.
std::vector<MeshAttribute> MakeAttributes(const Mesh& m) {
  const uint32_t n = m.num_vertices();
  MeshAttribute normal{AttributeKind::kNormal, ComponentType::kFloat, false, 3, 10, {}};
  MeshAttribute uv{AttributeKind::kTexcoord, ComponentType::kFloat, false, 2, 12, {}};
  MeshAttribute tangent{AttributeKind::kTangent, ComponentType::kFloat, false, 4, 10, {}};
  MeshAttribute color{AttributeKind::kColor, ComponentType::kUint8, true, 4, 0, {}};
  MeshAttribute joints{AttributeKind::kJoints, ComponentType::kUint16, false, 4, 0, {}};
  MeshAttribute weights{AttributeKind::kWeights, ComponentType::kFloat, false, 4, 12, {}};
  MeshAttribute exact{AttributeKind::kGeneric, ComponentType::kFloat, false, 3, 0, {}};
  MeshAttribute shorts{AttributeKind::kGeneric, ComponentType::kInt16, true, 2, 0, {}};
  for (uint32_t v = 0; v < n; ++v) {
    const float* p = &m.positions[3 * size_t(v)];
    double len = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
    if (len == 0) len = 1;
    for (int k = 0; k < 3; ++k) normal.values.push_back(double(float(p[k] / len)));
    uv.values.push_back(double(float(0.5 + std::atan2(p[1], p[0]) / (2 * kPi) + (v % 7 == 0 ? 0.25 : 0.0))));
    uv.values.push_back(double(float(3.0 * p[2] - 1.5)));  // outside [0, 1]: over its own range
    const double t[3] = {-p[1] / len, p[0] / len, 0.0};
    const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1]) > 0 ? std::sqrt(t[0] * t[0] + t[1] * t[1]) : 1;
    for (int k = 0; k < 3; ++k) tangent.values.push_back(tl > 0 && t[0] * t[0] + t[1] * t[1] > 0 ? double(float(t[k] / tl)) : k == 0);
    tangent.values.push_back(v % 3 == 0 ? -1.0 : 1.0);
    for (int k = 0; k < 4; ++k) color.values.push_back(double(int(127 + 120 * std::sin(3 * p[k % 3] + k)) & 255));
    for (int k = 0; k < 4; ++k) joints.values.push_back(double((v / 5 + 3 * k) % 70));
    const double w0 = 0.5 + 0.4 * std::sin(2 * p[0]);
    const double ws[4] = {w0, (1 - w0) * 0.6, (1 - w0) * 0.3, (1 - w0) * 0.1};
    for (double w : ws) weights.values.push_back(double(float(w)));
    for (int k = 0; k < 3; ++k) exact.values.push_back(double(float(p[k] * 1.7f + 0.1f * float(v % 5))));
    shorts.values.push_back(double(int(3000 * p[0]) % 32767));
    shorts.values.push_back(double(-int(v % 32768)));
  }
  return {normal, uv, tangent, color, joints, weights, exact, shorts};
}

double AngleDegrees(const double* a, const double* b) {
  double dot = 0, la = 0, lb = 0;
  for (int k = 0; k < 3; ++k) {
    dot += a[k] * b[k];
    la += a[k] * a[k];
    lb += b[k] * b[k];
  }
  const double c = std::clamp(dot / std::sqrt(la * lb), -1.0, 1.0);
  return std::acos(c) * 180 / kPi;
}

// Every decoded attribute against the input, through vertex_map.
void ExpectWithinBounds(const std::vector<MeshAttribute>& in, const Mesh& dec, const std::vector<uint32_t>& map) {
  ASSERT_EQ(dec.attributes.size(), in.size());
  for (size_t k = 0; k < in.size(); ++k) {
    SCOPED_TRACE("attribute " + std::to_string(k) + " (" + AttributeKindName(in[k].kind) + ")");
    const MeshAttribute& a = in[k];
    const MeshAttribute& d = dec.attributes[k];
    ASSERT_EQ(d.kind, a.kind);
    ASSERT_EQ(d.type, a.type);
    ASSERT_EQ(d.normalized, a.normalized);
    ASSERT_EQ(d.components, a.components);
    ASSERT_EQ(d.bits, a.bits);
    const size_t c = size_t(a.components);
    ASSERT_EQ(d.values.size(), map.size() * c);
    double lo = 1e300, hi = -1e300;
    for (double x : a.values) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    double worst = 0;
    for (size_t i = 0; i < map.size(); ++i) {
      const double* x = &a.values[map[i] * c];
      const double* y = &d.values[i * c];
      if (a.kind == AttributeKind::kNormal || a.kind == AttributeKind::kTangent) {
        worst = std::max(worst, AngleDegrees(x, y));
        double l2 = 0;
        for (int j = 0; j < 3; ++j) l2 += y[j] * y[j];
        EXPECT_NEAR(std::sqrt(l2), 1.0, 1e-6) << "unit length";
        if (c == 4) {
          EXPECT_EQ(x[3], y[3]) << "tangent handedness";
        }
      } else if (a.bits == 0) {
        for (size_t j = 0; j < c; ++j) ASSERT_EQ(x[j], y[j]) << "vertex " << i << ": exact";
      } else {
        for (size_t j = 0; j < c; ++j) worst = std::max(worst, std::abs(x[j] - y[j]));
      }
    }
    if (a.kind == AttributeKind::kNormal || a.kind == AttributeKind::kTangent) {
      EXPECT_LE(worst, 0.2) << "degrees at 10 octahedral bits";
    } else if (a.bits > 0) {
      // Half a quantization step of the attribute's own range, plus binary32
      // rounding; weights that sum to 1 keep doing so, their largest
      // component taking the others' errors.
      const double half = 0.5 * (hi - lo) / double((1 << a.bits) - 1) * (a.kind == AttributeKind::kWeights ? c : 1);
      EXPECT_LE(worst, half * 1.001 + 4e-7 * std::max(std::abs(lo), std::abs(hi)));
      if (a.kind == AttributeKind::kWeights) {
        for (size_t i = 0; i < map.size(); ++i) {
          double sum = 0;
          for (size_t j = 0; j < c; ++j) sum += d.values[i * c + j];
          ASSERT_NEAR(sum, 1.0, 1e-6) << "vertex " << i;
        }
      }
    }
  }
}

struct Case {
  std::string name;
  Mesh mesh;
};

std::vector<Case> Cases() {
  return {{"icosphere", test::Icosphere(3)},
          {"seams", test::SplitSeams()},
          {"components", test::Concat({test::Icosphere(2), test::Disc(4, 10), test::Tetrahedron()})},
          {"nonmanifold", test::Concat({test::Bowtie(), test::FinEdge(3), test::WithDegenerateFaces()})},
          {"isolated", test::WithIsolatedVertices()}};
}

TEST(Attributes, EveryKindRoundTripsInBothModes) {
  for (const Case& c : Cases()) {
    for (GeometryMode mode : {GeometryMode::kTg, GeometryMode::kBspline}) {
      SCOPED_TRACE(c.name + " " + GeometryModeName(mode));
      Mesh m = c.mesh;
      m.attributes = MakeAttributes(m);
      EncodeOptions o;
      o.mode = mode;
      if (mode == GeometryMode::kBspline) {
        o.patches = 4;
        o.grid = 6;
        o.tg_component_vertices = 0;
      }
      auto enc = Encode(m, o);
      ASSERT_TRUE(enc.ok()) << enc.status().ToString();
      ASSERT_EQ(enc->stats.attributes.size(), m.attributes.size());
      bool tangent_from_normal = false, surface = false;
      for (const AttributeStats& a : enc->stats.attributes) {
        tangent_from_normal |= a.predictor.find("tangent from normal") != std::string::npos;
        surface |= a.predictor.find("surface normal") != std::string::npos ||
                   a.predictor.find("from (u, v)") != std::string::npos;
      }
      EXPECT_EQ(enc->bytes[5], mode == GeometryMode::kBspline ? 9 : surface ? 5 : tangent_from_normal ? 4 : 3)
          << "mode tg streams with attributes are version 1.3, 1.4 with the tangent-from-normal prediction, 1.5 with "
             "the surface ones; mode bspline streams are 1.9";
      auto dec = Decode(enc->bytes.data(), enc->bytes.size());
      ASSERT_TRUE(dec.ok()) << dec.status().ToString();
      EXPECT_EQ(test::CompareConnectivity(m, *dec, enc->vertex_map, enc->face_map), "");
      ExpectWithinBounds(m.attributes, *dec, enc->vertex_map);
      // The stream without attributes decodes to the same positions.
      Mesh plain = c.mesh;
      auto p = Encode(plain, o);
      ASSERT_TRUE(p.ok());
      auto pd = Decode(p->bytes.data(), p->bytes.size());
      ASSERT_TRUE(pd.ok());
      EXPECT_EQ(pd->positions, dec->positions);
      EXPECT_TRUE(pd->attributes.empty());
      auto info = Inspect(enc->bytes.data(), enc->bytes.size());
      ASSERT_TRUE(info.ok());
      ASSERT_EQ(info->attributes.size(), m.attributes.size());
      size_t sum = 0;
      for (const AttributeStats& a : info->attributes) sum += a.bytes;
      const size_t payload = sum + 2;  // the section's flags and count
      const size_t framing = 1 + (payload < 128 ? 1 : payload < 16384 ? 2 : 3);
      for (const SectionSize& sec : info->sections) {
        if (sec.name == "attributes") {
          EXPECT_EQ(sec.bytes, payload + framing);
        }
      }
      for (size_t k = 0; k < m.attributes.size(); ++k) {
        EXPECT_EQ(info->attributes[k].predictor, enc->stats.attributes[k].predictor);
        EXPECT_EQ(info->attributes[k].bytes, enc->stats.attributes[k].bytes);
      }
    }
  }
}

// At a seam, the copies of a position keep their own values.
TEST(Attributes, SeamsStaySplit) {
  Mesh m = test::SplitSeams();
  ASSERT_GT(m.num_vertices(), 0u);
  MeshAttribute id{AttributeKind::kGeneric, ComponentType::kUint32, false, 1, 0, {}};
  for (uint32_t v = 0; v < m.num_vertices(); ++v) id.values.push_back(double(v));
  m.attributes = {id};
  auto enc = Encode(m, EncodeOptions());
  ASSERT_TRUE(enc.ok());
  auto dec = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(dec.ok());
  ASSERT_EQ(dec->attributes.size(), 1u);
  for (size_t i = 0; i < enc->vertex_map.size(); ++i) EXPECT_EQ(dec->attributes[0].values[i], double(enc->vertex_map[i]));
}

// Mode bspline in 8 patches of 8 x 8, three control layers in 600 bytes and
// refinement layers: several prefixes on a small mesh.
EncodeOptions LayeredBspline() {
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.patches = 8;
  o.grid = 8;
  o.layers = 3;
  o.control_bytes = 600;
  o.refine_step = 1.0 / 1023;
  return o;
}

// A bspline prefix with the first control layer has every attribute, the
// same as the whole stream.
TEST(Attributes, BsplinePrefixesHoldThemWhole) {
  Mesh m = test::Concat({test::Icosphere(3), test::Torus(30, 12)});
  m.attributes = MakeAttributes(m);
  auto enc = Encode(m, LayeredBspline());
  ASSERT_TRUE(enc.ok()) << enc.status().ToString();
  ASSERT_GE(enc->layer_prefix.size(), 4u);
  auto whole = Decode(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(whole.ok());
  DecodeOptions prefix;
  prefix.allow_prefix = true;
  for (size_t k = 0; k < enc->layer_prefix.size(); ++k) {
    auto part = Decode(enc->bytes.data(), enc->layer_prefix[k], prefix);
    ASSERT_TRUE(part.ok()) << part.status().ToString();
    EXPECT_EQ(part->positions, enc->layer_positions[k]) << "layer " << k + 1;
    ASSERT_EQ(part->attributes.size(), whole->attributes.size());
    for (size_t a = 0; a < whole->attributes.size(); ++a) EXPECT_EQ(part->attributes[a].values, whole->attributes[a].values);
  }
}

// Mode bspline's predictions from the surfaces (stream 1.5), forced on the
// attributes they apply to: every attribute still round-trips within its
// bound and the stream says 1.5 (a 1.4 label is corrupt). Every prefix
// decodes the same attributes as the whole stream: the predictions read
// the patches' maps (connectivity only) and the first control layer's
// surfaces, which every prefix holds.
TEST(Attributes, SurfacePredictionsInModeBspline) {
  Mesh m = test::Concat({test::Icosphere(3), test::Torus(30, 12), test::SplitSeams()});
  m.attributes = MakeAttributes(m);
  for (int predictor : {6, 7, 128 + 6, 128 + 7}) {
    SCOPED_TRACE("predictor " + std::to_string(predictor));
    const bool normals = (predictor & 127) == 6;
    EncodeOptions o = LayeredBspline();
    o.tg_component_vertices = 0;
    o.attribute_predictors = {predictor};
    auto enc = Encode(m, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    const size_t forced = normals ? 0 : 1;  // MakeAttributes: normal, texcoord, ...
    const std::string name = std::string(predictor & 128 ? "copies, " : "") +
                             (normals ? "surface normal" : "texcoord from (u, v)");
    ASSERT_EQ(enc->stats.attributes[forced].predictor, name);
    ASSERT_EQ(enc->stats.attributes[forced].tried.size(), 1u) << "a forced prediction is the only one tried";
    // Mode bspline streams are 1.9 (bare codestreams); that the surface
    // predictions are refused in a stream older than 1.5 is checked on the
    // 1.5 golden stream (Golden.SurfacePredictionsOfVersions1_5To1_9).
    EXPECT_EQ(enc->bytes[5], 9);
    auto whole = Decode(enc->bytes.data(), enc->bytes.size());
    ASSERT_TRUE(whole.ok()) << whole.status().ToString();
    ExpectWithinBounds(m.attributes, *whole, enc->vertex_map);
    DecodeOptions prefix;
    prefix.allow_prefix = true;
    ASSERT_GE(enc->layer_prefix.size(), 3u);
    for (size_t k = 0; k < enc->layer_prefix.size(); ++k) {
      auto part = Decode(enc->bytes.data(), enc->layer_prefix[k], prefix);
      ASSERT_TRUE(part.ok()) << part.status().ToString();
      ASSERT_EQ(part->attributes.size(), whole->attributes.size());
      for (size_t a = 0; a < whole->attributes.size(); ++a) {
        EXPECT_EQ(part->attributes[a].values, whole->attributes[a].values) << "layer " << k + 1 << " attribute " << a;
      }
    }
  }
}

TEST(Attributes, AttachEqualsEncodeWithAttributes) {
  Mesh m = test::Icosphere(3);
  const std::vector<MeshAttribute> attrs = MakeAttributes(m);
  Mesh with = m;
  with.attributes = attrs;
  auto a = Encode(with, EncodeOptions());
  auto session = EncoderSession::Create(m, EncodeOptions());
  ASSERT_TRUE(a.ok() && session.ok());
  auto b = (*session)->Encode(EncodeOptions());
  ASSERT_TRUE(b.ok());
  std::vector<MeshAttribute> ordered = attrs;
  for (size_t k = 0; k < attrs.size(); ++k) {
    const size_t c = size_t(attrs[k].components);
    for (size_t i = 0; i < b->vertex_map.size(); ++i) {
      for (size_t j = 0; j < c; ++j) ordered[k].values[i * c + j] = attrs[k].values[b->vertex_map[i] * c + j];
    }
  }
  std::vector<MeshAttribute> predicted;
  auto plain = Decode(b->bytes.data(), b->bytes.size());
  ASSERT_TRUE(plain.ok());
  ASSERT_TRUE(AttachAttributes(*plain, ordered, &*b, &predicted).ok());
  EXPECT_EQ(a->bytes, b->bytes);
  auto dec = Decode(b->bytes.data(), b->bytes.size());
  ASSERT_TRUE(dec.ok());
  ASSERT_EQ(predicted.size(), dec->attributes.size());
  for (size_t k = 0; k < predicted.size(); ++k) EXPECT_EQ(predicted[k].values, dec->attributes[k].values) << k;
}

TEST(Attributes, BadAttributesAreErrors) {
  Mesh m = test::Icosphere(1);
  MeshAttribute a{AttributeKind::kTexcoord, ComponentType::kFloat, false, 2, 12, {}};
  a.values.assign(size_t(m.num_vertices()) * 2 - 1, 0.0);
  m.attributes = {a};
  EXPECT_EQ(Encode(m, EncodeOptions()).status().code(), StatusCode::kInvalidArgument) << "one value short";
  m.attributes[0].values.assign(size_t(m.num_vertices()) * 2, 0.5);
  m.attributes[0].values[3] = NAN;
  EXPECT_EQ(Encode(m, EncodeOptions()).status().code(), StatusCode::kInvalidArgument) << "NaN";
  m.attributes[0].values[3] = 0.5;
  m.attributes[0].bits = 25;
  EXPECT_EQ(Encode(m, EncodeOptions()).status().code(), StatusCode::kInvalidArgument) << "25 bits";
  MeshAttribute j{AttributeKind::kJoints, ComponentType::kUint8, false, 1, 0, {}};
  j.values.assign(m.num_vertices(), 3.0);
  j.values[0] = 256;
  m.attributes = {j};
  EXPECT_EQ(Encode(m, EncodeOptions()).status().code(), StatusCode::kInvalidArgument) << "256 in a u8";
}

TEST(Attributes, VersionAndDamageAreChecked) {
  Mesh m = test::Concat({test::Icosphere(2), test::SplitSeams()});
  m.attributes = MakeAttributes(m);
  auto enc = Encode(m, EncodeOptions());
  ASSERT_TRUE(enc.ok());
  std::vector<uint8_t> old = enc->bytes;
  old[5] = 2;
  EXPECT_EQ(Decode(old.data(), old.size()).status().code(), StatusCode::kCorrupt) << "attributes before 1.3";
  // Find the attributes section: after the topology section.
  auto info = Inspect(enc->bytes.data(), enc->bytes.size());
  ASSERT_TRUE(info.ok());
  size_t start = 6, end = 0;
  for (const SectionSize& s : info->sections) {
    if (s.name == "attributes") {
      end = start + s.bytes;
      break;
    }
    start += s.bytes;
  }
  ASSERT_GT(end, start);
  for (size_t n = start; n < end; n += 7) EXPECT_FALSE(Decode(enc->bytes.data(), n).ok());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bad = enc->bytes;
    for (int f = 0; f < 2; ++f) bad[start + rng() % (end - start)] ^= uint8_t(1u << (rng() % 8));
    auto r = Decode(bad.data(), bad.size());
    if (!r.ok()) continue;
    for (const MeshAttribute& a : r->attributes) ASSERT_EQ(a.values.size(), size_t(r->num_vertices()) * a.components);
  }
}

}  // namespace
}  // namespace splinemesh
