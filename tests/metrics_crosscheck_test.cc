// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The distortion metric against an independent implementation: MeshLab's
// "Hausdorff Distance" filter (meshlabserver, Debian package meshlab, run
// under xvfb-run since it needs an OpenGL context), on real meshes from
// ../shared/meshes and their decoded versions. MeshLab samples one surface
// (vertices plus area-uniform face samples) and reports the max, mean and
// RMS distance to the other: one direction of ours, per direction.
//
// Skips when meshlabserver, xvfb-run or ../shared is missing, unless
// SPLINEMESH_REQUIRE_MESHLAB is set (CI sets it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "distortion.h"
#include "mesh_io.h"
#include "splinemesh/splinemesh.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace splinemesh {
namespace {

bool HaveTool(const std::string& name) { return std::system(("command -v " + name + " > /dev/null 2>&1").c_str()) == 0; }

// The project's PLY writer (binary little-endian), which MeshLab reads.
void WritePlyFile(const std::string& path, const Mesh& m) {
  MeshData d;
  d.positions = m.positions;
  d.indices = m.indices;
  ASSERT_TRUE(WriteMeshFile(path, d).ok()) << path;
}

struct MeshlabResult {
  double max = -1, mean = -1, rms = -1;
};

// One direction: samples on `sampled`, distances to `target`.
MeshlabResult RunMeshlab(const std::string& dir, const std::string& sampled, const std::string& target,
                         size_t samples, bool vertices) {
  const std::string script = dir + "/hausdorff.mlx";
  {
    std::ofstream s(script);
    s << "<!DOCTYPE FilterScript>\n<FilterScript>\n <filter name=\"Hausdorff Distance\">\n"
      << "  <Param type=\"RichMesh\" value=\"0\" name=\"SampledMesh\"/>\n"
      << "  <Param type=\"RichMesh\" value=\"1\" name=\"TargetMesh\"/>\n"
      << "  <Param type=\"RichBool\" value=\"false\" name=\"SaveSample\"/>\n"
      << "  <Param type=\"RichBool\" value=\"" << (vertices ? "true" : "false") << "\" name=\"SampleVert\"/>\n"
      << "  <Param type=\"RichBool\" value=\"false\" name=\"SampleEdge\"/>\n"
      << "  <Param type=\"RichBool\" value=\"false\" name=\"SampleFauxEdge\"/>\n"
      << "  <Param type=\"RichBool\" value=\"true\" name=\"SampleFace\"/>\n"
      << "  <Param type=\"RichInt\" value=\"" << samples << "\" name=\"SampleNum\"/>\n"
      << "  <Param type=\"RichAbsPerc\" value=\"1000\" min=\"0\" max=\"1000\" name=\"MaxDist\"/>\n"
      << " </filter>\n</FilterScript>\n";
  }
  const std::string log = dir + "/meshlab.log";
  const std::string cmd = "xvfb-run -a meshlabserver -i '" + sampled + "' -i '" + target + "' -s '" + script +
                          "' > '" + log + "' 2>&1";
  MeshlabResult r;
  if (std::system(cmd.c_str()) != 0) return r;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  // "min : 0.000000   max 0.016085   mean : 0.004380   RMS : 0.005101" (absolute, first occurrence)
  static const std::regex kLine(R"(min : ([0-9.eE+-]+)\s+max ([0-9.eE+-]+)\s+mean : ([0-9.eE+-]+)\s+RMS : ([0-9.eE+-]+))");
  std::smatch m;
  const std::string t = text.str();
  if (std::regex_search(t, m, kLine)) {
    r.max = std::stod(m[2]);
    r.mean = std::stod(m[3]);
    r.rms = std::stod(m[4]);
  }
  return r;
}

TEST(MetricsCrossCheck, AgreesWithMeshlabOnRealMeshes) {
  const bool required = std::getenv("SPLINEMESH_REQUIRE_MESHLAB") != nullptr;
  if (!HaveTool("meshlabserver") || !HaveTool("xvfb-run")) {
    if (required) FAIL() << "meshlabserver or xvfb-run missing";
    GTEST_SKIP() << "meshlabserver or xvfb-run missing (apt-get install meshlab xvfb)";
  }
  const std::string shared = test::SharedDir() + "/meshes";
  const bool have_shared = std::filesystem::exists(shared + "/fandisk.obj");
  const std::string dir = ::testing::TempDir() + "/metrics_crosscheck";
  std::filesystem::create_directories(dir);

  struct Case {
    std::string mesh;
    GeometryMode mode;
    double bpv;  // bspline rate; tg uses qp
    int qp;
  };
  // A generated torus always (so that the check runs without ../shared),
  // then real meshes.
  std::vector<Case> cases = {{"generated torus", GeometryMode::kTg, 0, 6}};
  if (have_shared) {
    cases.push_back({"fandisk", GeometryMode::kTg, 0, 7});
    cases.push_back({"homer", GeometryMode::kBspline, 3.0, 0});
    cases.push_back({"stanford-bunny", GeometryMode::kBspline, 2.5, 0});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.mesh);
    Mesh ref;
    if (c.mesh == "generated torus") {
      ref = test::Torus(80, 40);
    } else {
      auto data = ReadMeshFile(shared + "/" + c.mesh + ".obj");
      ASSERT_TRUE(data.ok()) << data.status().ToString();
      ref = WeldedMesh(*data);
    }
    EncodeOptions o;
    o.mode = c.mode;
    if (c.mode == GeometryMode::kTg) o.position_bits = c.qp;
    else o.target_bpv = c.bpv;
    auto enc = Encode(ref, o);
    ASSERT_TRUE(enc.ok()) << enc.status().ToString();
    auto dec = Decode(enc->bytes.data(), enc->bytes.size());
    ASSERT_TRUE(dec.ok());
    const size_t samples = 10 * size_t(ref.num_vertices());
    DistortionOptions dopt;
    dopt.samples = samples;
    auto ours = MeasureDistortion(ref, *dec, dopt);
    ASSERT_TRUE(ours.ok());
    const std::string a = dir + "/ref.ply", b = dir + "/test.ply";
    WritePlyFile(a, ref);
    WritePlyFile(b, *dec);
    // With vertex samples for the maximum (ours sees the vertices too);
    // face samples only for mean and RMS, since MeshLab averages over its
    // samples, vertices counted like face samples, where ours are surface
    // integrals (area-weighted). With vertex samples its mean on fandisk,
    // whose triangles vary much in size, is 2-7% above ours.
    const MeshlabResult fwd_v = RunMeshlab(dir, a, b, samples, true), bwd_v = RunMeshlab(dir, b, a, samples, true);
    MeshlabResult fwd = RunMeshlab(dir, a, b, samples, false), bwd = RunMeshlab(dir, b, a, samples, false);
    ASSERT_GT(fwd_v.max, 0) << "meshlabserver failed; see " << dir << "/meshlab.log";
    ASSERT_GT(bwd_v.max, 0);
    ASSERT_GT(fwd.max, 0);
    ASSERT_GT(bwd.max, 0);
    fwd.max = fwd_v.max;
    bwd.max = bwd_v.max;
    std::printf("%s: forward max %.6g / %.6g (ours / meshlab), mean %.6g / %.6g, rms %.6g / %.6g\n", c.mesh.c_str(),
                ours->forward.max, fwd.max, ours->forward.mean, fwd.mean, ours->forward.rms, fwd.rms);
    std::printf("%s: backward max %.6g / %.6g, mean %.6g / %.6g, rms %.6g / %.6g\n", c.mesh.c_str(), ours->backward.max,
                bwd.max, ours->backward.mean, bwd.mean, ours->backward.rms, bwd.rms);
    auto near = [](double x, double y, double rel) { return std::abs(x - y) <= rel * std::max(std::abs(x), std::abs(y)); };
    // Different random sample points: the maximum (usually at a vertex)
    // within 2%, mean and RMS within 4% (measured: at most 0.5% on homer
    // and the bunny, 2.9% on fandisk's backward RMS; a mean that counted
    // samples instead of area would be 5-7% off there).
    EXPECT_TRUE(near(ours->forward.max, fwd.max, 0.02)) << ours->forward.max << " vs " << fwd.max;
    EXPECT_TRUE(near(ours->backward.max, bwd.max, 0.02)) << ours->backward.max << " vs " << bwd.max;
    EXPECT_TRUE(near(ours->forward.mean, fwd.mean, 0.04)) << ours->forward.mean << " vs " << fwd.mean;
    EXPECT_TRUE(near(ours->backward.mean, bwd.mean, 0.04)) << ours->backward.mean << " vs " << bwd.mean;
    EXPECT_TRUE(near(ours->forward.rms, fwd.rms, 0.04)) << ours->forward.rms << " vs " << fwd.rms;
    EXPECT_TRUE(near(ours->backward.rms, bwd.rms, 0.04)) << ours->backward.rms << " vs " << bwd.rms;
  }
}

}  // namespace
}  // namespace splinemesh
