// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// `splinemesh compare` on a small generated mesh: every output file is
// written, the table agrees with results.json, the renders are non-empty
// images of the right size.
#include "compare.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "baselines.h"
#include "mesh_io.h"
#include "render.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Width and height from a PNG's IHDR chunk.
bool PngSize(const fs::path& p, int* w, int* h) {
  const std::string b = ReadText(p);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0 || b.compare(12, 4, "IHDR") != 0) return false;
  auto be32 = [&](size_t o) {
    return int((uint32_t(uint8_t(b[o])) << 24) | (uint32_t(uint8_t(b[o + 1])) << 16) |
               (uint32_t(uint8_t(b[o + 2])) << 8) | uint32_t(uint8_t(b[o + 3])));
  };
  *w = be32(16);
  *h = be32(20);
  return true;
}

class CompareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new Mesh(test::Torus(40, 20));
    CompareOptions o;
    o.rates = {3, 8};
    auto r = RunCompare(*mesh_, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    result_ = new CompareResult(std::move(*r));
    result_->input = "torus";
    // Per process: ctest runs each test of this suite in its own process,
    // several at once.
    dir_ = new std::string(::testing::TempDir() + "/compare_test_" + std::to_string(getpid()));
    fs::remove_all(*dir_);
    std::vector<std::string> notes;
    ASSERT_TRUE(WriteCompareOutputs(*result_, *mesh_, *dir_, &notes).ok());
    notes_ = new std::vector<std::string>(notes);
  }
  static Mesh* mesh_;
  static CompareResult* result_;
  static std::string* dir_;
  static std::vector<std::string>* notes_;
};
Mesh* CompareTest::mesh_ = nullptr;
CompareResult* CompareTest::result_ = nullptr;
std::string* CompareTest::dir_ = nullptr;
std::vector<std::string>* CompareTest::notes_ = nullptr;

TEST_F(CompareTest, EveryCodecRunsAndIsMeasured) {
  ASSERT_NE(result_, nullptr);
  for (const std::string& c : AllCompareCodecs()) {
    size_t n = 0;
    for (const ComparePoint& p : result_->points) {
      if (p.codec != c || p.bytes == 0) continue;
      ++n;
      EXPECT_GT(p.distortion.hausdorff, 0) << c << " " << p.parameter;
      EXPECT_GE(p.distortion.hausdorff, p.distortion.rms) << c << " " << p.parameter;
      EXPECT_GT(p.distortion.normal_deviation, 0) << c << " " << p.parameter;
      EXPECT_LT(p.distortion.normal_deviation, 90) << c << " " << p.parameter;
      EXPECT_NEAR(p.bpv, 8.0 * double(p.bytes) / mesh_->num_vertices(), 1e-9);
    }
    EXPECT_GT(n, 0u) << c;
  }
  // More position bits, smaller error, for the quantizing codecs (from 6
  // bits on: with fewer, where the grid falls decides more than its step).
  for (const char* c : {"tg", "draco", "meshopt"}) {
    std::map<int, double> by_bits, deviation;
    for (const ComparePoint& p : result_->points) {
      if (p.codec != c || p.bytes == 0) continue;
      by_bits[std::stoi(p.parameter.substr(p.parameter.find('=') + 1))] = p.distortion.hausdorff;
      deviation[std::stoi(p.parameter.substr(p.parameter.find('=') + 1))] = p.distortion.normal_deviation;
    }
    ASSERT_EQ(by_bits.size(), std::string(c) == "meshopt" ? 13u : 14u) << c;
    for (int b = 7; b <= 16; ++b) EXPECT_LE(by_bits[b], by_bits[b - 1] * 1.02) << c << " " << b;
    // Finer quantization, smoother shading.
    EXPECT_LT(deviation[16], 0.5 * deviation[8]) << c;
  }
}

TEST_F(CompareTest, WritesEveryOutputFile) {
  ASSERT_NE(dir_, nullptr);
  for (const char* f : {"results.json", "results.csv", "index.html", "rd.gp", "renders/original.png",
                        "renders/original_detail.png"}) {
    EXPECT_TRUE(fs::exists(fs::path(*dir_) / f)) << f;
    EXPECT_GT(fs::file_size(fs::path(*dir_) / f), 100u) << f;
  }
  const bool have_gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  if (have_gnuplot || std::getenv("SPLINEMESH_REQUIRE_GNUPLOT")) {
    EXPECT_TRUE(fs::exists(fs::path(*dir_) / "rd.png"));
    EXPECT_TRUE(fs::exists(fs::path(*dir_) / "rd.svg"));
    int w = 0, h = 0;
    ASSERT_TRUE(PngSize(fs::path(*dir_) / "rd.png", &w, &h));
    EXPECT_EQ(w, 2000) << "Hausdorff, RMS and normal deviation panels";
    EXPECT_EQ(h, 600);
  } else {
    EXPECT_FALSE(notes_->empty()) << "a missing gnuplot must be said";
  }
  const std::string html = ReadText(fs::path(*dir_) / "index.html");
  EXPECT_NE(html.find("rd.png"), std::string::npos);
  EXPECT_NE(html.find("renders/original.png"), std::string::npos);
  EXPECT_NE(html.find("Our saving at equal normal deviation"), std::string::npos);
  // Every image the page shows exists.
  for (size_t at = html.find("src='"); at != std::string::npos; at = html.find("src='", at + 1)) {
    const size_t end = html.find('\'', at + 5);
    const std::string src = html.substr(at + 5, end - at - 5);
    if (src == "rd.png" && !have_gnuplot) continue;
    EXPECT_TRUE(fs::exists(fs::path(*dir_) / src)) << src;
  }
}

TEST_F(CompareTest, TableAgreesWithResultsJson) {
  ASSERT_NE(dir_, nullptr);
  const json doc = json::parse(ReadText(fs::path(*dir_) / "results.json"));
  ASSERT_EQ(doc["points"].size(), result_->points.size());
  ASSERT_EQ(doc["savings_at_equal_hausdorff"].size(), result_->savings.size());
  ASSERT_EQ(result_->savings.size(), 2u);  // both rates reached on this mesh
  const std::string table = CompareTable(*result_);
  for (const json& row : doc["savings_at_equal_hausdorff"]) {
    // Our bytes are those of the splinemesh run at that rate.
    const std::string param = "bpv=" + std::to_string(int(row["bits_per_vertex"].get<double>()));
    size_t ours = 0;
    for (const json& p : doc["points"]) {
      if (p["codec"] == "splinemesh" && p["parameter"] == param) ours = p["bytes"].get<size_t>();
    }
    EXPECT_EQ(row["ours_bytes"].get<size_t>(), ours);
    EXPECT_NE(table.find("| " + std::to_string(ours) + " |"), std::string::npos) << table;
    // Each baseline's bytes at our error, recomputed from its points in the JSON.
    for (const auto& [codec, b] : row["baselines"].items()) {
      std::vector<ComparePoint> sweep;
      for (const json& p : doc["points"]) {
        if (p["codec"] != codec || p["bytes"].get<size_t>() == 0) continue;
        ComparePoint c;
        c.bytes = p["bytes"].get<size_t>();
        c.distortion.hausdorff = p["hausdorff"].get<double>();
        sweep.push_back(c);
      }
      std::vector<const ComparePoint*> ptrs;
      for (const ComparePoint& c : sweep) ptrs.push_back(&c);
      const double expect = BytesAtHausdorff(ptrs, row["ours_hausdorff"].get<double>());
      if (expect > 0) {
        ASSERT_FALSE(b["bytes_at_equal_hausdorff"].is_null()) << codec;
        EXPECT_NEAR(b["bytes_at_equal_hausdorff"].get<double>(), expect, 1e-6 * expect) << codec;
        EXPECT_NEAR(b["saving"].get<double>(), 1 - double(ours) / expect, 1e-9) << codec;
        char cell[32];
        std::snprintf(cell, sizeof cell, "%.0f (", expect);
        EXPECT_NE(table.find(cell), std::string::npos) << codec << " " << cell << "\n" << table;
      } else {
        EXPECT_TRUE(b["bytes_at_equal_hausdorff"].is_null()) << codec;
      }
    }
  }
  // One CSV row per point, plus the header.
  const std::string csv = ReadText(fs::path(*dir_) / "results.csv");
  EXPECT_EQ(size_t(std::count(csv.begin(), csv.end(), '\n')), result_->points.size() + 1);
}

TEST_F(CompareTest, RendersAreNonEmptyImagesOfTheRightSize) {
  ASSERT_NE(dir_, nullptr);
  size_t renders = 0;
  for (const auto& e : fs::directory_iterator(fs::path(*dir_) / "renders")) {
    int w = 0, h = 0;
    ASSERT_TRUE(PngSize(e.path(), &w, &h)) << e.path();
    const std::string name = e.path().filename().string();
    if (name.rfind("side_by_side", 0) == 0) {
      EXPECT_EQ(h, 800) << e.path();
      EXPECT_GT(w, 800 * 4) << "original and at least four codecs side by side";
      EXPECT_EQ((w + 4) % 804, 0) << "whole 800-pixel panels with 4-pixel gaps";
    } else if (name.find("_detail.png") != std::string::npos) {
      EXPECT_EQ(w, 400) << e.path();
      EXPECT_EQ(h, 400) << e.path();
    } else {
      EXPECT_EQ(w, 800) << e.path();
      EXPECT_EQ(h, 800) << e.path();
    }
    ++renders;
  }
  EXPECT_GE(renders, 4u);
  // The object covers a good part of the frame and is shaded (not one flat
  // colour): rendered directly here, the pixels that files hold.
  auto img = RenderMesh(*mesh_, CameraFor(*mesh_), 320, 320);
  ASSERT_TRUE(img.ok());
  size_t object = 0;
  int lo = 255, hi = 0;
  for (size_t i = 0; i < img->rgb.size(); i += 3) {
    const int r = img->rgb[i], g = img->rgb[i + 1], b = img->rgb[i + 2];
    if (!(r == g && g == b && r >= 235)) {  // not background
      ++object;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  }
  EXPECT_GT(object, size_t(320 * 320 / 10));
  EXPECT_GT(hi - lo, 60) << "shading varies across the surface";
}

// Vertex colours replace the grey: a mesh coloured red renders red where
// it is hit (but in the shadows and highlights), the grey one nowhere, and
// colours that do not match the vertices are refused.
TEST_F(CompareTest, RendersVertexColours) {
  std::vector<float> red(size_t(mesh_->num_vertices()) * 3, 0.0f);
  for (size_t i = 0; i < red.size(); i += 3) red[i] = 1.0f;
  for (const std::vector<float>* colours : {&red, static_cast<std::vector<float>*>(nullptr)}) {
    auto img = RenderMesh(*mesh_, CameraFor(*mesh_), 160, 160, colours);
    ASSERT_TRUE(img.ok()) << img.status().ToString();
    size_t object = 0, reddish = 0;
    for (size_t i = 0; i < img->rgb.size(); i += 3) {
      const int r = img->rgb[i], g = img->rgb[i + 1], b = img->rgb[i + 2];
      if (r == g && g == b && r >= 235) continue;  // background
      ++object;
      if (r > g + 40 && r > b + 40) ++reddish;
    }
    EXPECT_GT(object, size_t(160 * 160 / 10));
    if (colours != nullptr) EXPECT_GT(reddish, object * 3 / 4);
    else EXPECT_EQ(reddish, 0u);
  }
  red.pop_back();
  EXPECT_EQ(RenderMesh(*mesh_, CameraFor(*mesh_), 16, 16, &red).status().code(), StatusCode::kInvalidArgument);
  // The heat scale runs from blue to red and clamps.
  float lo[3], hi[3], over[3];
  HeatColor(0, lo);
  HeatColor(1, hi);
  HeatColor(7, over);
  EXPECT_GT(lo[2], lo[0]);
  EXPECT_GT(hi[0], hi[2]);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(over[k], hi[k]);
}

// A square pyramid on its base: up is +Z when the base faces -Z, +Y when
// it faces -Y (the axes swapped), and +Y for a flat square (no base).
TEST(Render, UpAxisStandsTheModelOnItsBase) {
  Mesh pyramid;
  pyramid.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, 1};
  pyramid.indices = {0, 2, 1, 0, 3, 2, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  EXPECT_EQ(UpAxis(pyramid), 4);
  Mesh turned = pyramid;
  for (size_t i = 0; i < turned.positions.size(); i += 3) std::swap(turned.positions[i + 1], turned.positions[i + 2]);
  for (size_t f = 0; f < turned.indices.size(); f += 3) std::swap(turned.indices[f + 1], turned.indices[f + 2]);
  EXPECT_EQ(UpAxis(turned), 2);
  Mesh flat;
  flat.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  flat.indices = {0, 1, 2, 0, 2, 3};
  EXPECT_EQ(UpAxis(flat), 2);
  // A slab lying in XZ, too thin along Y to stand on Y: its broad -Y side
  // still outweighs the narrow -Z rim, so up stays +Y.
  Mesh slab;
  slab.positions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0.05f, 0, 1, 0.05f, 0, 1, 0.05f, 1, 0, 0.05f, 1};
  slab.indices = {0, 1, 2, 0, 2, 3,  4, 6, 5, 4, 7, 6,  0, 5, 1, 0, 4, 5,  3, 2, 6, 3, 6, 7,
                  0, 3, 7, 0, 7, 4,  1, 5, 6, 1, 6, 2};
  EXPECT_EQ(UpAxis(slab), 2);
  // The camera's up follows.
  EXPECT_EQ(CameraFor(pyramid).up[2], 1);
  EXPECT_EQ(CameraFor(turned).up[1], 1);
}

// A label darkens the image's top left corner and nothing far from it.
TEST(Render, LabelsAreDrawnIntoTheImage) {
  Image img;
  img.width = img.height = 200;
  img.rgb.assign(200 * 200 * 3, 240);
  const std::vector<uint8_t> before = img.rgb;
  ASSERT_TRUE(DrawLabel(&img, {"draco qp=11", "Hausdorff 0.120%, 40°"}).ok());
  size_t dark_corner = 0, changed_far = 0;
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 200; ++x) {
      const size_t i = (size_t(y) * 200 + x) * 3;
      if (y < 50 && x < 180 && img.rgb[i] < 128) ++dark_corner;
      if (y >= 60 && img.rgb[i] != before[i]) ++changed_far;
    }
  }
  EXPECT_GT(dark_corner, 100u);
  EXPECT_EQ(changed_far, 0u);
  Image bad;
  EXPECT_EQ(DrawLabel(&bad, {"x"}).code(), StatusCode::kInvalidArgument);
}

// The paper's setting is a codec compare runs only when asked for: 50
// patches of 24 x 24 (more where the segmentation splits), no refinement.
TEST(Compare, PaperSettingOnlyWhenAskedFor) {
  const std::vector<std::string> defaults = AllCompareCodecs(), known = KnownCompareCodecs();
  EXPECT_EQ(std::count(defaults.begin(), defaults.end(), "paper"), 0);
  EXPECT_EQ(std::count(known.begin(), known.end(), "paper"), 1);
  const Mesh m = test::Torus(120, 60);
  CompareOptions o;
  o.codecs = {"paper", "tg"};
  o.rates = {40};
  auto r = RunCompare(m, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  size_t paper = 0;
  for (const ComparePoint& p : r->points) {
    if (p.codec != "paper") continue;
    ASSERT_GT(p.bytes, 0u) << p.note;
    ++paper;
    EXPECT_NEAR(p.bpv, 40, 40 * 0.05);
    EXPECT_EQ(p.note.rfind("bspline ", 0), 0u) << p.note;
    EXPECT_NE(p.note.find("x24^2"), std::string::npos) << p.note;
    EXPECT_GE(std::stoi(p.note.substr(8)), 50) << p.note;
    EXPECT_GT(p.distortion.hausdorff, 0);
  }
  EXPECT_EQ(paper, 1u);
}

// With normals, texture coordinates and colours, compare runs each codec
// with them: every run codes all three, splinemesh's decoded attributes are
// within their quantization bounds of the input (matched vertex by vertex),
// Draco's are measured, and results.json and index.html carry them.
TEST(Compare, AttributesOfEveryCodec) {
  const Mesh t = test::Torus(40, 20);
  MeshData d;
  d.positions = t.positions;
  d.indices = t.indices;
  const uint32_t n = t.num_vertices();
  std::vector<double> nsum(size_t(n) * 3, 0.0);
  for (size_t f = 0; f < t.indices.size(); f += 3) {
    const float* a = &t.positions[3 * size_t(t.indices[f])];
    const float* b = &t.positions[3 * size_t(t.indices[f + 1])];
    const float* c = &t.positions[3 * size_t(t.indices[f + 2])];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double x[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j) nsum[3 * size_t(t.indices[f + k]) + j] += x[j];
    }
  }
  for (uint32_t v = 0; v < n; ++v) {
    const double* q = &nsum[3 * size_t(v)];
    const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (int j = 0; j < 3; ++j) d.normals.push_back(float(q[j] / l));
    const float* p = &t.positions[3 * size_t(v)];
    d.texcoords.insert(d.texcoords.end(), {0.5f + 0.3f * p[0], 0.5f + 0.3f * p[1]});
    d.colors.insert(d.colors.end(), {0.5f + 0.4f * std::sin(3 * p[0]), 0.5f + 0.4f * std::cos(2 * p[1]), 0.25f, 1.0f});
  }
  const std::vector<AttributeRun> runs = CompareAttributes(d);
  ASSERT_EQ(runs.size(), 3u);
  for (const AttributeRun& r : runs) {
    SCOPED_TRACE(r.codec);
    ASSERT_GT(r.bytes, 0u) << r.note;
    ASSERT_EQ(r.parts.size(), 3u);
    for (const AttributeRun::Part& p : r.parts) EXPECT_GT(p.bytes, 0u) << p.attribute;
    ASSERT_GE(r.errors.normal_max, 0);
    ASSERT_GE(r.errors.uv_max, 0);
    ASSERT_GE(r.errors.color_max, 0);
    if (r.codec == "draco") continue;
    EXPECT_LE(r.errors.normal_max, 0.2) << "degrees at 10 octahedral bits";
    EXPECT_LE(r.errors.uv_max, 0.5 / 4095 * 1.01 + 1e-6) << "half a 12-bit step of the range";
    EXPECT_LE(r.errors.color_max, 0.5 * 0.8 / 255 * 1.01 + 1e-6) << "half an 8-bit step of the colours' range";
    EXPECT_FALSE(r.parts[0].predictor.empty());
  }
  EXPECT_NE(AttributeTable(runs, n).find("| draco |"), std::string::npos);
  CompareResult r;
  r.input = "torus with attributes";
  r.attributes = runs;
  r.attribute_vertices = n;
  const std::string dir = ::testing::TempDir() + "/compare_attributes_" + std::to_string(getpid());
  fs::remove_all(dir);
  std::vector<std::string> notes;
  ASSERT_TRUE(WriteCompareOutputs(r, t, dir, &notes).ok());
  const json doc = json::parse(ReadText(fs::path(dir) / "results.json"));
  ASSERT_TRUE(doc.contains("attributes"));
  ASSERT_EQ(doc["attributes"]["runs"].size(), 3u);
  EXPECT_EQ(doc["attributes"]["runs"][2]["codec"], "draco");
  EXPECT_EQ(doc["attributes"]["runs"][0]["attributes"].size(), 3u);
  EXPECT_NE(ReadText(fs::path(dir) / "index.html").find("<h2>Attributes</h2>"), std::string::npos);
}

TEST(Compare, RejectsBadRequests) {
  const Mesh m = test::Torus(12, 6);
  CompareOptions o;
  o.codecs = {"draco", "zip"};
  EXPECT_EQ(RunCompare(m, o).status().code(), StatusCode::kInvalidArgument);
  o.codecs = {"draco"};
  o.rates = {-1};
  EXPECT_EQ(RunCompare(m, o).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(RunCompare(Mesh(), CompareOptions()).status().code(), StatusCode::kInvalidArgument);
}

// Our lossless connectivity (connectivity and topology sections) against
// Draco run through libdraco (edgebreaker, -cl 10) at one position bit,
// where its stream is almost all connectivity: smaller on every shared mesh.
TEST(Baselines, ConnectivitySmallerThanDracoAtOneBit) {
  const std::vector<std::string> files = test::SharedMeshes();
  if (files.empty()) GTEST_SKIP() << "no meshes in " << test::SharedDir() << "/meshes";
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    auto data = ReadMeshFile(path);
    ASSERT_TRUE(data.ok()) << data.status().ToString();
    const Mesh mesh = WeldedMesh(*data);  // the same input for both, as compare gives it
    auto enc = Encode(mesh, EncodeOptions());
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    size_t ours = 0;
    for (const auto& s : enc->stats.sections) {
      if (s.name == "connectivity" || s.name == "topology") ours += s.bytes;
    }
    const std::vector<uint8_t> draco = DracoEncode(mesh, 10, 1);
    ASSERT_FALSE(draco.empty());
    EXPECT_LT(ours, draco.size()) << "ours " << ours << " bytes, Draco at qp 1 " << draco.size() << " bytes";
  }
}

}  // namespace
}  // namespace splinemesh
