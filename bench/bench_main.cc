// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// splinemesh_bench: size and speed of the `tg` mode next to Draco (libdraco,
// edgebreaker, -cl 10) on every mesh of a directory.
//
//   splinemesh_bench tg [--meshes DIR] [--qp 8,10,12,14] [--repeat N] [--json FILE]
//   splinemesh_bench bspline [--meshes DIR] [--names a,b,...] [--bpv 2,2.5,3,4,6,8] [--stretch S] [--smoothing X] [--json FILE]
//   splinemesh_bench refine [--meshes DIR] [--names ...] [--qp ...] [--splits ...] [--control ...]
//                           [--sparse T] [--patches N] [--grid N]
//   splinemesh_bench nearlossless [--meshes DIR] [--names ...] [--qp 8,10,12]
//   splinemesh_bench subdivide IN OUT [--split K]
//   splinemesh_bench compare [--meshes DIR] [--out DIR] [--jobs N]
//   splinemesh_bench assets [--gltf DIR] [--tools DIR]   (assets.cc)
//   splinemesh_bench normals [--meshes DIR] [--qp 14] [--qn 10] [FILE ...]
//   splinemesh_bench errors [--meshes DIR] [--names a,b] [--bpv 2,3,4,6] [--out DIR]  (errors.cc)
//   splinemesh_bench paper [--meshes DIR] [--names a,b] [--out docs/paper] [--jobs N]   (paper.cc)
//   splinemesh_bench stages MESH [--mode tg|bspline] [--qp 12] [--bpv 3] [--repeat 3]
//   splinemesh_bench embedded [--meshes DIR] [--names a,b] [--bpv 4,6,8,12] [--from 1] [--splits 0]   (embedded.cc)
//
// The bspline bench encodes each mesh at every total rate (--bpv), decodes
// it, and measures the symmetric Hausdorff and RMS surface distance to the
// input (metrics/, relative to the diagonal); Draco is swept over qp 3..14
// and interpolated, in log-error, to the same error, which gives the bits
// Draco needs for our quality. The floor is the error with near-lossless
// control points.
//
// Both codecs get the same input: positions welded (bitwise-equal positions
// become one vertex) and vertices no face uses removed, since Draco drops
// them. Times are the best of N in-process runs.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "assets.h"
#include "baselines.h"
#include "bench_util.h"
#include "compare.h"
#include "distortion.h"
#include "embedded.h"
#include "errors.h"
#include "geometry_choice.h"
#include "mesh_io.h"
#include "paper.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {
namespace {

double BestMs(int repeat, const std::function<void()>& f) {
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return best;
}

int RunTg(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<int> qps = {8, 10, 12, 14};
  int repeat = 3;
  std::string json_path;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--qp" && i + 1 < argc) qps = ParseList(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<std::string> files = MeshFiles(dir);
  if (files.empty()) return 1;
  std::string json = "[\n";
  std::printf("| mesh | V | conn bpv (ours) | conn bpv (draco qp1) |");
  for (int q : qps) std::printf(" qp%d ours B | qp%d draco B | ratio |", q, q);
  std::printf(" enc ms ours/draco (qp12) | dec ms ours/draco (qp12) |\n|---|---|---|---|");
  for (size_t i = 0; i < qps.size(); ++i) std::printf("---|---|---|");
  std::printf("---|---|\n");
  bool all_smaller = true;
  for (const std::string& path : files) {
    Mesh mesh;
    if (!LoadWelded(path, &mesh)) return 1;
    const double nv = mesh.num_vertices();
    const std::string name = std::filesystem::path(path).stem().string();
    EncodeOptions o1;
    o1.position_bits = 1;
    auto e1 = Encode(mesh, o1);
    if (!e1.ok()) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), e1.status().ToString().c_str());
      return 1;
    }
    size_t conn = 0;
    for (const auto& s : e1->stats.sections) {
      if (s.name == "connectivity" || s.name == "topology") conn += s.bytes;
    }
    const auto d1 = DracoEncode(mesh, 10, 1);
    std::printf("| %s | %u | %.3f | %.3f |", name.c_str(), mesh.num_vertices(), 8.0 * conn / nv, 8.0 * d1.size() / nv);
    json += "  {\"mesh\": \"" + name + "\", \"vertices\": " + std::to_string(mesh.num_vertices()) +
            ", \"connectivity_bpv\": " + std::to_string(8.0 * conn / nv) +
            ", \"draco_qp1_bpv\": " + std::to_string(8.0 * d1.size() / nv) + ", \"qp\": [";
    double enc_ours = 0, enc_draco = 0, dec_ours = 0, dec_draco = 0;
    for (size_t qi = 0; qi < qps.size(); ++qi) {
      const int q = qps[qi];
      EncodeOptions o;
      o.position_bits = q;
      Result<EncodedMesh> ours = Status(StatusCode::kInternal, "not run");
      const double te = BestMs(repeat, [&] { ours = Encode(mesh, o); });
      if (!ours.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), ours.status().ToString().c_str());
        return 1;
      }
      const double td = BestMs(repeat, [&] { (void)Decode(ours->bytes.data(), ours->bytes.size()); });
      std::vector<uint8_t> dr;
      const double tde = BestMs(repeat, [&] { dr = DracoEncode(mesh, 10, q); });
      Mesh dm;
      const double tdd = BestMs(repeat, [&] { DracoDecode(dr, &dm); });
      if (q == 12) {
        enc_ours = te;
        enc_draco = tde;
        dec_ours = td;
        dec_draco = tdd;
      }
      const double ratio = double(ours->bytes.size()) / double(dr.size());
      all_smaller &= ours->bytes.size() < dr.size();
      std::printf(" %zu | %zu | %.3f |", ours->bytes.size(), dr.size(), ratio);
      json += std::string(qi ? ", " : "") + "{\"qp\": " + std::to_string(q) +
              ", \"ours_bytes\": " + std::to_string(ours->bytes.size()) +
              ", \"draco_bytes\": " + std::to_string(dr.size()) + ", \"ours_encode_ms\": " + std::to_string(te) +
              ", \"ours_decode_ms\": " + std::to_string(td) + ", \"draco_encode_ms\": " + std::to_string(tde) +
              ", \"draco_decode_ms\": " + std::to_string(tdd) + "}";
    }
    std::printf(" %.1f / %.1f | %.1f / %.1f |\n", enc_ours, enc_draco, dec_ours, dec_draco);
    json += "]},\n";
    std::fflush(stdout);
  }
  if (json.size() > 2) json.erase(json.size() - 2, 1);
  json += "]\n";
  if (!json_path.empty()) {
    std::ofstream(json_path) << json;
  }
  std::printf("\nsmaller than Draco everywhere: %s\n", all_smaller ? "yes" : "no");
  return 0;
}


struct RdPoint {
  double bpv = 0, hausdorff = 0, rms = 0;
};

// Bits per vertex a curve of (bpv, error) points needs to reach `error`,
// interpolating linearly in (bpv, log error) between the two points whose
// errors bracket it; < 0 if the curve never gets there or always beats it.
double BpvAtError(std::vector<RdPoint> curve, double error, bool use_rms) {
  std::sort(curve.begin(), curve.end(), [](const RdPoint& a, const RdPoint& b) { return a.bpv < b.bpv; });
  auto e = [&](const RdPoint& p) { return std::log(std::max(use_rms ? p.rms : p.hausdorff, 1e-12)); };
  const double target = std::log(error);
  for (size_t i = 0; i + 1 < curve.size(); ++i) {
    const double e0 = e(curve[i]), e1 = e(curve[i + 1]);
    if (e0 >= target && e1 <= target && e0 > e1) {
      const double t = (e0 - target) / (e0 - e1);
      return curve[i].bpv + t * (curve[i + 1].bpv - curve[i].bpv);
    }
  }
  return -1;
}

int RunBspline(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<std::string> names = {"stanford-bunny", "fandisk", "rocker-arm", "cheburashka", "homer"};
  std::vector<double> rates = {2, 2.5, 3, 4, 6, 8};
  std::string json_path;
  EncodeOptions base;
  base.mode = GeometryMode::kBspline;
  bool search = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--names" && i + 1 < argc) names = SplitCommas(argv[++i]);
    else if (a == "--bpv" && i + 1 < argc) rates = ParseDoubles(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--patches" && i + 1 < argc) base.patches = uint32_t(std::stoi(argv[++i]));
    else if (a == "--grid" && i + 1 < argc) base.grid = std::stoi(argv[++i]);
    else if (a == "--stretch" && i + 1 < argc) base.stretch_steps = std::stoi(argv[++i]);
    else if (a == "--smoothing" && i + 1 < argc) base.smoothing = std::stod(argv[++i]);
    else if (a == "--corner-bits" && i + 1 < argc) base.corner_bits = std::stoi(argv[++i]);
    else if (a == "--layers" && i + 1 < argc) base.layers = std::stoi(argv[++i]);
    else if (a == "--resampled-fit") base.resampled_fit = true;
    else if (a == "--search") search = true;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("| mesh | bpv | Hausdorff %% | RMS %% | Draco bpv at equal Hausdorff | saving | Draco bpv at equal RMS | saving |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::string json = "[\n";
  for (const std::string& name : names) {
    Mesh mesh;
    if (!LoadNamedMesh(dir, name, &mesh)) return 1;
    const double nv = mesh.num_vertices();
    std::vector<RdPoint> draco;
    std::string dj;
    for (int q = 3; q <= 14; ++q) {
      const auto bytes = DracoEncode(mesh, 10, q);
      Mesh dm;
      if (bytes.empty() || !DracoDecode(bytes, &dm)) {
        std::fprintf(stderr, "%s: Draco failed at qp %d\n", name.c_str(), q);
        return 1;
      }
      auto d = MeasureDistortion(mesh, dm);
      if (!d.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), d.status().ToString().c_str());
        return 1;
      }
      draco.push_back({8.0 * bytes.size() / nv, d->hausdorff, d->rms});
      dj += std::string(dj.empty() ? "" : ", ") + "{\"qp\": " + std::to_string(q) + ", \"bpv\": " +
            std::to_string(draco.back().bpv) + ", \"hausdorff\": " + std::to_string(d->hausdorff) +
            ", \"rms\": " + std::to_string(d->rms) + "}";
    }
    auto run = [&](const EncodeOptions& o, RdPoint* pt, double* encode_ms, double* decode_ms) -> bool {
      if (search) {
        // The converter's rate control, trying neighbouring layouts.
        GeometryGoal goal;
        goal.search_layouts = true;
        const auto t0 = std::chrono::steady_clock::now();
        auto c = ChooseAndEncode(mesh, o, goal);
        const auto t1 = std::chrono::steady_clock::now();
        if (!c.ok()) {
          std::fprintf(stderr, "%s: %s\n", name.c_str(), c.status().ToString().c_str());
          return false;
        }
        auto d = MeasureDistortion(mesh, c->decoded);
        if (!d.ok()) return false;
        *pt = {8.0 * c->encoded.bytes.size() / nv, d->hausdorff, d->rms};
        *encode_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        *decode_ms = c->decode_ms;
        return true;
      }
      const auto t0 = std::chrono::steady_clock::now();
      auto enc = Encode(mesh, o);
      const auto t1 = std::chrono::steady_clock::now();
      if (!enc.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), enc.status().ToString().c_str());
        return false;
      }
      auto dec = Decode(enc->bytes.data(), enc->bytes.size());
      const auto t2 = std::chrono::steady_clock::now();
      if (!dec.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), dec.status().ToString().c_str());
        return false;
      }
      auto d = MeasureDistortion(mesh, *dec);
      if (!d.ok()) return false;
      *pt = {8.0 * enc->bytes.size() / nv, d->hausdorff, d->rms};
      *encode_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
      *decode_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
      return true;
    };
    std::string oj;
    for (double r : rates) {
      EncodeOptions o = base;
      o.target_bpv = r;
      RdPoint pt;
      double te = 0, td = 0;
      if (!run(o, &pt, &te, &td)) {
        std::printf("| %s | %.2f | (cannot reach this rate) | | | | | |\n", name.c_str(), r);
        continue;
      }
      const double dh = BpvAtError(draco, pt.hausdorff, false), dr = BpvAtError(draco, pt.rms, true);
      auto cell = [](double draco_bpv, double ours) {
        char buf[64];
        if (draco_bpv < 0) std::snprintf(buf, sizeof buf, "out of Draco's range | -");
        else std::snprintf(buf, sizeof buf, "%.2f | %.0f%%", draco_bpv, 100.0 * (1 - ours / draco_bpv));
        return std::string(buf);
      };
      std::printf("| %s | %.2f | %.3f | %.4f | %s | %s |\n", name.c_str(), pt.bpv, 100 * pt.hausdorff, 100 * pt.rms,
                  cell(dh, pt.bpv).c_str(), cell(dr, pt.bpv).c_str());
      std::fflush(stdout);
      oj += std::string(oj.empty() ? "" : ", ") + "{\"target_bpv\": " + std::to_string(r) + ", \"bpv\": " +
            std::to_string(pt.bpv) + ", \"hausdorff\": " + std::to_string(pt.hausdorff) + ", \"rms\": " +
            std::to_string(pt.rms) + ", \"draco_bpv_equal_hausdorff\": " + std::to_string(dh) +
            ", \"draco_bpv_equal_rms\": " + std::to_string(dr) + ", \"encode_ms\": " + std::to_string(te) +
            ", \"decode_ms\": " + std::to_string(td) + "}";
    }
    // Floor: control points at (nearly) full precision.
    EncodeOptions o = base;
    if (search) o.target_bytes = 1u << 24;  // every layout at its floor; the best kept
    else o.control_bytes = 1u << 24;
    o.layers = 1;
    RdPoint floor;
    double te = 0, td = 0;
    if (run(o, &floor, &te, &td)) {
      std::printf("| %s | floor %.2f | %.3f | %.4f | encode %.0f ms | | decode %.0f ms | |\n", name.c_str(), floor.bpv,
                  100 * floor.hausdorff, 100 * floor.rms, te, td);
    }
    json += "  {\"mesh\": \"" + name + "\", \"vertices\": " + std::to_string(mesh.num_vertices()) + ", \"ours\": [" + oj +
            "], \"floor\": {\"bpv\": " + std::to_string(floor.bpv) + ", \"hausdorff\": " +
            std::to_string(floor.hausdorff) + ", \"rms\": " + std::to_string(floor.rms) + "}, \"draco\": [" + dj +
            "]},\n";
    std::fflush(stdout);
  }
  if (json.size() > 2) json.erase(json.size() - 2, 1);
  json += "]\n";
  if (!json_path.empty()) std::ofstream(json_path) << json;
  return 0;
}

// Refinement layers: one bspline session per mesh (automatic layout), the
// control points at --control bytes per vertex, refinement to the step of
// tg at qp N (N in --qp); each point next
// to Draco and tg at the same Hausdorff / RMS error.
int RunRefine(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<std::string> names = {"stanford-bunny", "fandisk", "rocker-arm", "cheburashka", "homer"};
  std::vector<int> qps = {6, 8, 10, 12, 14};
  std::vector<double> control = {0.5, 1, 2};  // control codestream bits per vertex
  std::vector<int> splits = {2};
  double sparse = 0;
  uint32_t patches = 0;
  int grid = 0, steps = 2;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--names" && i + 1 < argc) names = SplitCommas(argv[++i]);
    else if (a == "--qp" && i + 1 < argc) qps = ParseList(argv[++i]);
    else if (a == "--splits" && i + 1 < argc) splits = ParseList(argv[++i]);
    else if (a == "--control" && i + 1 < argc) control = ParseDoubles(argv[++i]);
    else if (a == "--sparse" && i + 1 < argc) sparse = std::stod(argv[++i]);
    else if (a == "--patches" && i + 1 < argc) patches = uint32_t(std::stoi(argv[++i]));
    else if (a == "--grid" && i + 1 < argc) grid = std::stoi(argv[++i]);
    else if (a == "--steps" && i + 1 < argc) steps = std::stoi(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("| mesh | control bpv | qp | splits | bpv | Hausdorff %% | RMS %% | Draco bpv (H) | tg bpv (H) | Draco bpv (RMS) | dec ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : names) {
    Mesh mesh;
    if (!LoadNamedMesh(dir, name, &mesh)) return 1;
    const double nv = mesh.num_vertices();
    std::vector<RdPoint> draco, tg;
    for (int q = 3; q <= 16; ++q) {
      if (q <= 14) {
        const auto bytes = DracoEncode(mesh, 10, q);
        Mesh dm;
        if (bytes.empty() || !DracoDecode(bytes, &dm)) return 1;
        auto d = MeasureDistortion(mesh, dm);
        if (!d.ok()) return 1;
        draco.push_back({8.0 * bytes.size() / nv, d->hausdorff, d->rms});
      }
      EncodeOptions o;
      o.position_bits = q;
      auto e = Encode(mesh, o);
      auto dm = e.ok() ? Decode(e->bytes.data(), e->bytes.size()) : Result<Mesh>(e.status());
      if (!dm.ok()) return 1;
      auto d = MeasureDistortion(mesh, *dm);
      if (!d.ok()) return 1;
      tg.push_back({8.0 * e->bytes.size() / nv, d->hausdorff, d->rms});
    }
    const double side = ScaleOf(mesh).side;
    EncodeOptions bo;
    bo.mode = GeometryMode::kBspline;
    bo.patches = patches;
    bo.grid = grid;
    bo.stretch_steps = steps;
    auto session = EncoderSession::Create(mesh, bo);
    if (!session.ok()) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), session.status().ToString().c_str());
      return 1;
    }
    for (double cb : control) {
      for (int qp : qps) {
          for (int sp : splits) {
            EncodeOptions r = bo;
            r.layers = 2;
            r.control_bytes = uint32_t(cb * nv / 8);
            r.refine_step = qp > 0 ? side / ((1 << qp) - 1) : 0;
            r.refine_splits = sp;
            r.refine_sparse = sparse * (qp > 0 ? r.refine_step : side / 1023);
            auto e = (*session)->Encode(r);
            if (!e.ok()) {
              std::fprintf(stderr, "%s: %s\n", name.c_str(), e.status().ToString().c_str());
              return 1;
            }
            const auto t0 = std::chrono::steady_clock::now();
            auto dm = Decode(e->bytes.data(), e->bytes.size());
            const double dec_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            if (!dm.ok()) {
              std::fprintf(stderr, "%s: decode %s\n", name.c_str(), dm.status().ToString().c_str());
              return 1;
            }
            if (dm->positions != e->layer_positions.back()) std::fprintf(stderr, "%s: decode differs from the encoder's\n", name.c_str());
            auto d = MeasureDistortion(mesh, *dm);
            if (!d.ok()) return 1;
            const double bpv = 8.0 * e->bytes.size() / nv;
            std::printf("| %s | %.2f | %d | %d | %.2f | %.4f | %.5f | %.2f | %.2f | %.2f | %.0f |\n", name.c_str(), cb, qp,
                        sp, bpv, 100 * d->hausdorff, 100 * d->rms, BpvAtError(draco, d->hausdorff, false),
                        BpvAtError(tg, d->hausdorff, false), BpvAtError(draco, d->rms, true), dec_ms);
            std::fflush(stdout);
          }
      }
    }
  }
  return 0;
}

// Near-lossless: for each mesh and qp N, the error bound of N-bit
// quantization E (half a qp-N cell's diagonal, relative to the bounding-box
// diagonal) and the streams that keep every vertex within it: tg at qp N,
// bspline with refinement (`--near-lossless N --mode bspline`) and auto; the
// largest vertex error each has, against E.
int RunNearLossless(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<std::string> names = {"stanford-bunny", "fandisk", "rocker-arm", "cheburashka", "homer"};
  std::vector<int> qps = {8, 10, 12};
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--names" && i + 1 < argc) names = SplitCommas(argv[++i]);
    else if (a == "--qp" && i + 1 < argc) qps = ParseList(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("| mesh | qp | bound %% | tg bytes | tg max %% | bspline bytes | bspline max %% | bspline / tg | auto bytes | auto mode |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : names) {
    Mesh mesh;
    if (!LoadNamedMesh(dir, name, &mesh)) return 1;
    const double diag = ScaleOf(mesh).diagonal;
    auto max_error = [&](const ChosenGeometry& c) {
      return MaxVertexError(mesh, c.decoded.positions, c.encoded.vertex_map) / diag;
    };
    for (int qp : qps) {
      GeometryGoal goal;
      goal.near_lossless_qp = qp;
      EncodeOptions tg;
      tg.position_bits = qp;
      auto t = ChooseAndEncode(mesh, tg, GeometryGoal());
      EncodeOptions bo;
      bo.mode = GeometryMode::kBspline;
      auto b = ChooseAndEncode(mesh, bo, goal);
      GeometryGoal ag = goal;
      ag.auto_mode = true;
      auto a = ChooseAndEncode(mesh, tg, ag);
      if (!t.ok() || !b.ok() || !a.ok()) {
        std::fprintf(stderr, "%s qp %d: %s %s %s\n", name.c_str(), qp, t.status().ToString().c_str(),
                     b.status().ToString().c_str(), a.status().ToString().c_str());
        return 1;
      }
      std::printf("| %s | %d | %.4f | %zu | %.4f | %zu | %.4f | %.3f | %zu | %s |\n", name.c_str(), qp,
                  100 * QuantizationError(mesh, qp), t->encoded.bytes.size(), 100 * max_error(*t),
                  b->encoded.bytes.size(), 100 * max_error(*b),
                  double(b->encoded.bytes.size()) / double(t->encoded.bytes.size()), a->encoded.bytes.size(),
                  GeometryModeName(a->options.mode));
      std::fflush(stdout);
    }
  }
  return 0;
}

// Splits every triangle into k * k (edge points shared between neighbours),
// which multiplies the vertex count by about k * k: a large mesh for the
// scaling measurements (bench/scale.sh). Positions are linear on the input
// triangles.
int RunSubdivide(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: splinemesh_bench subdivide IN OUT [--split K]\n");
    return 2;
  }
  const std::string in_path = argv[0], out_path = argv[1];
  int k = 2;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--split" && i + 1 < argc) k = std::stoi(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (k < 1 || k > 64) {
    std::fprintf(stderr, "--split must be 1..64\n");
    return 2;
  }
  auto data = ReadMeshFile(in_path);
  if (!data.ok()) {
    std::fprintf(stderr, "%s: %s\n", in_path.c_str(), data.status().ToString().c_str());
    return 1;
  }
  const Mesh in = WeldedMesh(*data);
  MeshData out;
  out.positions = in.positions;
  auto add = [&](uint32_t a, uint32_t b, uint32_t c, int i, int j) {
    const double s = double(i) / k, t = double(j) / k;
    for (int d = 0; d < 3; ++d) {
      const double pa = in.positions[3 * a + d], pb = in.positions[3 * b + d], pc = in.positions[3 * c + d];
      out.positions.push_back(float(pa + s * (pb - pa) + t * (pc - pa)));
    }
    return uint32_t(out.positions.size() / 3 - 1);
  };
  // Points on an edge, keyed by (lower id, higher id, steps from the lower).
  std::map<std::array<uint32_t, 3>, uint32_t> edge_points;
  std::vector<uint32_t> lattice(size_t(k + 1) * (k + 1));
  for (uint32_t f = 0; f < in.num_faces(); ++f) {
    const uint32_t a = in.indices[3 * f], b = in.indices[3 * f + 1], c = in.indices[3 * f + 2];
    auto id = [&](int i, int j) -> uint32_t& { return lattice[size_t(j) * (k + 1) + i]; };
    for (int j = 0; j <= k; ++j) {
      for (int i = 0; i + j <= k; ++i) {
        // Corners, then edges a-b (j = 0), a-c (i = 0), b-c (i + j = k).
        uint32_t e0 = 0, e1 = 0;
        int step = -1;
        if (i == 0 && j == 0) id(i, j) = a;
        else if (i == k) id(i, j) = b;
        else if (j == k) id(i, j) = c;
        else if (j == 0) e0 = a, e1 = b, step = i;
        else if (i == 0) e0 = a, e1 = c, step = j;
        else if (i + j == k) e0 = b, e1 = c, step = j;
        else id(i, j) = add(a, b, c, i, j);
        if (step >= 0) {
          const std::array<uint32_t, 3> key = {std::min(e0, e1), std::max(e0, e1), uint32_t(e0 < e1 ? step : k - step)};
          auto it = edge_points.find(key);
          id(i, j) = it != edge_points.end() ? it->second : (edge_points[key] = add(a, b, c, i, j));
        }
      }
    }
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i + j < k; ++i) {
        out.indices.insert(out.indices.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
        if (i + j + 1 < k) out.indices.insert(out.indices.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  const Status st = WriteMeshFile(out_path, out);
  if (!st.ok()) {
    std::fprintf(stderr, "%s: %s\n", out_path.c_str(), st.ToString().c_str());
    return 1;
  }
  std::printf("%s: %u vertices, %u triangles\n", out_path.c_str(), out.num_vertices(), out.num_faces());
  return 0;
}

// `splinemesh compare` over every mesh of a directory, and one summary:
// our mean bit saving at equal Hausdorff error against each baseline over
// our rates from 2 to 8 and from 8 to 16 bits per vertex.
int RunCompareBench(int argc, char** argv) {
  std::string dir = "../shared/meshes", out;
  CompareOptions options;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--jobs" && i + 1 < argc) options.jobs = std::stoi(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<std::string> files = MeshFiles(dir);
  if (files.empty()) return 1;
  struct Range {
    double lo, hi;
  };
  const Range ranges[2] = {{2, 8}, {8, 16}};
  std::vector<std::string> baselines;
  // [metric: Hausdorff, RMS, normal deviation][range]: baseline -> savings over every mesh
  constexpr int kMetrics = 3;
  std::map<std::string, std::vector<double>> all[kMetrics][2];
  std::string rows[kMetrics];
  for (const std::string& path : files) {
    const std::string name = std::filesystem::path(path).stem().string();
    Mesh mesh;
    if (!LoadWelded(path, &mesh)) return 1;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = RunCompare(mesh, options);
    if (!r.ok()) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), r.status().ToString().c_str());
      return 1;
    }
    r->input = path;
    if (!out.empty()) {
      std::vector<std::string> notes;
      const Status st = WriteCompareOutputs(*r, mesh, out + "/" + name, &notes);
      if (!st.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), st.ToString().c_str());
        return 1;
      }
      for (const std::string& n : notes) std::fprintf(stderr, "%s: %s\n", name.c_str(), n.c_str());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "%s: %zu runs in %.1f s\n", name.c_str(), r->points.size(), seconds);
    if (baselines.empty() && !r->savings.empty()) baselines = r->savings[0].codecs;
    for (int metric = 0; metric < kMetrics; ++metric) {
      std::string row = "| " + name + " | " + std::to_string(mesh.num_vertices()) + " |";
      for (const std::string& b : baselines) {
        for (int k = 0; k < 2; ++k) {
          double sum = 0;
          int n = 0, missing = 0;
          for (const CompareSaving& sv : r->savings) {
            if (sv.rate < ranges[k].lo || sv.rate > ranges[k].hi) continue;
            for (size_t i = 0; i < sv.codecs.size(); ++i) {
              if (sv.codecs[i] != b) continue;
              const double x = metric == 0 ? sv.saving[i] : metric == 1 ? sv.saving_rms[i] : sv.saving_visual[i];
              if (std::isfinite(x)) {
                sum += x;
                ++n;
                all[metric][k][b].push_back(x);
              } else {
                ++missing;
              }
            }
          }
          char cell[64];
          if (n == 0) std::snprintf(cell, sizeof cell, " - |");
          else if (missing) std::snprintf(cell, sizeof cell, " %+.0f%% (%d of %d) |", 100 * sum / n, n, n + missing);
          else std::snprintf(cell, sizeof cell, " %+.0f%% |", 100 * sum / n);
          row += cell;
        }
      }
      rows[metric] += row + "\n";
    }
  }
  const char* metric_names[kMetrics] = {"symmetric Hausdorff error", "RMS surface distance",
                                        "normal deviation (the visual metric)"};
  for (int metric = 0; metric < kMetrics; ++metric) {
    std::printf("%sMean bit saving of splinemesh (encode, mode auto) at equal %s, over our rates\n"
                "2-8 and 8-16 bits per vertex (rates 2,3,4,6,8,12,16; \"(n of m)\": rates where the baseline's sweep\n"
                "reaches our error):\n\n| mesh | vertices |",
                metric ? "\n" : "", metric_names[metric]);
    for (const std::string& b : baselines) std::printf(" %s 2-8 | %s 8-16 |", b.c_str(), b.c_str());
    std::printf("\n|---|---|");
    for (size_t i = 0; i < baselines.size(); ++i) std::printf("---|---|");
    std::printf("\n%s| all meshes | |", rows[metric].c_str());
    for (const std::string& b : baselines) {
      for (int k = 0; k < 2; ++k) {
        const std::vector<double>& v = all[metric][k][b];
        double sum = 0;
        for (double x : v) sum += x;
        if (v.empty()) std::printf(" - |");
        else std::printf(" %+.0f%% |", 100 * sum / double(v.size()));
      }
    }
    std::printf("\n");
  }
  return 0;
}

// Normals, bits per vertex of their payload at --qn: splinemesh in
// mode tg (its geometric prediction from the exact positions, and the one
// it chose) and in mode bspline at its defaults (the surface normal,
// predictor 6, forced, and the one it chose), next to Draco (libdraco at -cl 7,
// draco_encoder's default, and -cl 10: the stream with the normals less
// the stream without, the same -qp). Every mesh of --meshes with normals,
// and the files given.
int RunNormals(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  int qp = 14, qn = 10;
  std::vector<std::string> files;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--qp" && i + 1 < argc) qp = std::stoi(argv[++i]);
    else if (a == "--qn" && i + 1 < argc) qn = std::stoi(argv[++i]);
    else if (!a.empty() && a[0] != '-') files.push_back(a);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string x = e.path().extension().string();
    if (x == ".obj" || x == ".ply") found.push_back(e.path().string());
  }
  std::sort(found.begin(), found.end());
  found.insert(found.end(), files.begin(), files.end());
  std::printf("Normals at --qn %d (tg at --qp %d), bits per vertex of the attribute\n\n", qn, qp);
  std::printf("| mesh | vertices | tg geometric | tg chosen | bspline surface normal | bspline chosen | Draco -cl 7 | "
              "Draco -cl 10 |\n|---|---|---|---|---|---|---|---|\n");
  int rows = 0;
  for (const std::string& path : found) {
    auto data = ReadMeshFile(path);
    if (!data.ok() || data->normals.size() != data->positions.size() || data->normals.empty()) continue;
    Mesh m;
    m.positions = data->positions;
    m.indices = data->indices;
    MeshAttribute n{AttributeKind::kNormal, ComponentType::kFloat, false, 3, qn, {}};
    n.values.assign(data->normals.begin(), data->normals.end());
    m.attributes = {n};
    const double nv = double(m.num_vertices());
    std::string cells[4];
    for (int mode = 0; mode < 2; ++mode) {
      EncodeOptions o;
      o.mode = mode ? GeometryMode::kBspline : GeometryMode::kTg;
      o.position_bits = qp;
      auto enc = Encode(m, o);
      if (!enc.ok() || enc->stats.attributes.empty()) continue;
      const AttributeStats& a = enc->stats.attributes[0];
      // The geometric prediction (tried in mode tg; predictor 6 forced in
      // mode bspline), the copies form when it is the smaller.
      double own = -1;
      std::vector<std::pair<std::string, size_t>> own_tried = a.tried;
      if (mode == 1) {
        for (int p : {6, 128 + 6}) {
          o.attribute_predictors = {p};
          auto forced = Encode(m, o);
          if (forced.ok() && !forced->stats.attributes.empty()) {
            for (const auto& t : forced->stats.attributes[0].tried) own_tried.push_back(t);
          }
        }
      }
      for (const auto& [p, bytes] : own_tried) {
        if (p.find(mode ? "surface normal" : "geometric") != std::string::npos && (own < 0 || double(bytes) < own)) {
          own = double(bytes);
        }
      }
      char buf[96];
      std::snprintf(buf, sizeof(buf), "%.2f", own < 0 ? -1.0 : 8 * own / nv);
      cells[2 * mode] = buf;
      size_t chosen = SIZE_MAX;
      for (const auto& tried : a.tried) chosen = std::min(chosen, tried.second);
      std::snprintf(buf, sizeof(buf), "%.2f (%s)", 8 * double(chosen) / nv, a.predictor.c_str());
      cells[2 * mode + 1] = buf;
    }
    double draco[2] = {-1, -1};
    for (int k = 0; k < 2; ++k) {
      const int level = k ? 10 : 7;
      const std::vector<uint8_t> with = DracoEncode(m, level, qp, qn), without = DracoEncode(m, level, qp);
      if (!with.empty() && !without.empty()) draco[k] = 8 * (double(with.size()) - double(without.size())) / nv;
    }
    std::printf("| %s | %u | %s | %s | %s | %s | %.2f | %.2f |\n",
                std::filesystem::path(path).stem().string().c_str(), m.num_vertices(), cells[0].c_str(),
                cells[1].c_str(), cells[2].c_str(), cells[3].c_str(), draco[0], draco[1]);
    ++rows;
  }
  if (rows == 0) std::printf("(no mesh with normals)\n");
  return 0;
}

// Mode tg on local frames (stream 1.6) against the grid (1.0) and Draco
// (-cl 10): each variant's sweep over qp 3..16, and per variant the mean bit
// saving against Draco at equal symmetric Hausdorff error (and at equal RMS)
// over its points from 2 to 8 and from 8 to 16 bits per vertex.
int RunLocal(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<double> ratios = {1, 1.5, 2, 3};
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--ratios" && i + 1 < argc) ratios = ParseDoubles(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<std::string> files = MeshFiles(dir);
  if (files.empty()) return 1;
  std::vector<std::string> variants = {"grid"};
  auto fmt = [](const char* f, double x) {
    char b[32];
    std::snprintf(b, sizeof b, f, x);
    return std::string(b);
  };
  for (double r : ratios) variants.push_back("local " + fmt("%g", r));
  // [variant][range][metric] -> savings over every mesh
  std::vector<std::array<std::array<std::vector<double>, 2>, 2>> all(variants.size());
  std::printf("Mode tg: mean bit saving against Draco -cl 10 at equal symmetric Hausdorff (RMS), qp 3..16\n\n| mesh |");
  for (const std::string& v : variants) std::printf(" %s 2-8 | %s 8-16 |", v.c_str(), v.c_str());
  std::printf("\n|---|");
  for (size_t i = 0; i < variants.size(); ++i) std::printf("---|---|");
  std::printf("\n");
  for (const std::string& path : files) {
    Mesh mesh;
    if (!LoadWelded(path, &mesh)) return 1;
    const double nv = mesh.num_vertices();
    std::vector<ComparePoint> draco;
    for (int q = 3; q <= 16; ++q) {
      ComparePoint p;
      p.codec = "draco";
      const std::vector<uint8_t> bytes = DracoEncode(mesh, 10, q);
      if (bytes.empty() || !DracoDecode(bytes, &p.decoded)) {
        std::fprintf(stderr, "draco failed\n");
        return 1;
      }
      p.bytes = bytes.size();
      auto d = MeasureDistortion(mesh, p.decoded);
      if (!d.ok()) return 1;
      p.distortion = *d;
      p.decoded = Mesh();
      draco.push_back(std::move(p));
    }
    std::vector<const ComparePoint*> sweep;
    for (const ComparePoint& p : draco) sweep.push_back(&p);
    std::printf("| %s |", std::filesystem::path(path).stem().string().c_str());
    for (size_t v = 0; v < variants.size(); ++v) {
      double sum[2][2] = {{0, 0}, {0, 0}};
      int count[2][2] = {{0, 0}, {0, 0}};
      for (int q = 3; q <= 16; ++q) {
        EncodeOptions o;
        o.position_bits = q;
        o.tangent_ratio = v == 0 ? 0 : ratios[v - 1];
        auto e = Encode(mesh, o);
        if (!e.ok()) {
          std::fprintf(stderr, "%s\n", e.status().ToString().c_str());
          return 1;
        }
        auto dec = Decode(e->bytes.data(), e->bytes.size());
        if (!dec.ok()) {
          std::fprintf(stderr, "%s\n", dec.status().ToString().c_str());
          return 1;
        }
        DistortionOptions dopt;
        dopt.vertex_map = &e->vertex_map;
        auto d = MeasureDistortion(mesh, *dec, dopt);
        if (!d.ok()) return 1;
        const double bpv = 8.0 * double(e->bytes.size()) / nv;
        const int range = bpv >= 2 && bpv <= 8 ? 0 : bpv > 8 && bpv <= 16 ? 1 : -1;
        if (range < 0) continue;
        for (int metric = 0; metric < 2; ++metric) {
          const double b = BytesAtError(sweep, metric ? d->rms : d->hausdorff,
                                        metric ? ErrorMetric::kRms : ErrorMetric::kHausdorff);
          if (b <= 0) continue;
          const double saving = 1 - double(e->bytes.size()) / b;
          sum[range][metric] += saving;
          ++count[range][metric];
          all[v][range][metric].push_back(saving);
        }
      }
      for (int range = 0; range < 2; ++range) {
        std::printf(" %s (%s) |", count[range][0] ? fmt("%+.0f%%", 100 * sum[range][0] / count[range][0]).c_str() : "-",
                    count[range][1] ? fmt("%+.0f%%", 100 * sum[range][1] / count[range][1]).c_str() : "-");
      }
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("| all meshes |");
  for (size_t v = 0; v < variants.size(); ++v) {
    for (int range = 0; range < 2; ++range) {
      std::string cell[2];
      for (int metric = 0; metric < 2; ++metric) {
        const std::vector<double>& x = all[v][range][metric];
        double sum = 0;
        for (double y : x) sum += y;
        cell[metric] = x.empty() ? "-" : fmt("%+.0f%%", 100 * sum / double(x.size()));
      }
      std::printf(" %s (%s) |", cell[0].c_str(), cell[1].c_str());
    }
  }
  std::printf("\n");
  return 0;
}

// The decoder's stages (DecodeTimings), best of --repeat decodes of one
// mesh in one mode: where the decode time goes.
int RunStages(int argc, char** argv) {
  if (argc < 1) {
    std::fprintf(stderr, "usage: splinemesh_bench stages MESH [--mode tg|bspline] [--qp 12] [--bpv 3] [--repeat 3]\n");
    return 2;
  }
  const std::string path = argv[0];
  EncodeOptions o;
  o.mode = GeometryMode::kBspline;
  o.target_bpv = 3;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mode" && i + 1 < argc) {
      const std::string m = argv[++i];
      if (m != "tg" && m != "bspline") {
        std::fprintf(stderr, "--mode: tg or bspline\n");
        return 2;
      }
      o.mode = m == "tg" ? GeometryMode::kTg : GeometryMode::kBspline;
    } else if (a == "--qp" && i + 1 < argc) o.position_bits = std::stoi(argv[++i]);
    else if (a == "--bpv" && i + 1 < argc) o.target_bpv = std::stod(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (o.mode == GeometryMode::kTg) o.target_bpv = 0;
  Mesh mesh;
  if (!LoadWelded(path, &mesh)) return 1;
  auto enc = Encode(mesh, o);
  if (!enc.ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), enc.status().ToString().c_str());
    return 1;
  }
  DecodeTimings best;
  best.total = 1e30;
  for (int r = 0; r < repeat; ++r) {
    DecodeTimings t;
    DecodeOptions d;
    d.timings = &t;
    auto dec = Decode(enc->bytes.data(), enc->bytes.size(), d);
    if (!dec.ok()) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), dec.status().ToString().c_str());
      return 1;
    }
    if (t.total < best.total) best = t;
  }
  std::printf("%s: %u vertices, %zu bytes, best of %d decodes (ms)\n\n| stage | ms | share |\n|---|---|---|\n",
              path.c_str(), unsigned(mesh.num_vertices()), enc->bytes.size(), repeat);
  const std::pair<const char*, double> rows[] = {
      {"sections", best.sections},         {"connectivity", best.connectivity}, {"geometry tg", best.geometry_tg},
      {"patches", best.patches},           {"parameterize", best.parameterize}, {"image", best.image},
      {"surfaces", best.surfaces},         {"refine", best.refine},             {"attributes", best.attributes}};
  for (const auto& [name, ms] : rows) {
    if (ms > 0) std::printf("| %s | %.1f | %.0f%% |\n", name, ms, 100 * ms / best.total);
  }
  std::printf("| total | %.1f | |\n", best.total);
  return 0;
}

}  // namespace
}  // namespace splinemesh

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "tg") == 0) return splinemesh::RunTg(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "bspline") == 0) return splinemesh::RunBspline(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "nearlossless") == 0) return splinemesh::RunNearLossless(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "refine") == 0) return splinemesh::RunRefine(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "subdivide") == 0) return splinemesh::RunSubdivide(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "compare") == 0) return splinemesh::RunCompareBench(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "assets") == 0) return splinemesh::RunAssets(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "normals") == 0) return splinemesh::RunNormals(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "errors") == 0) return splinemesh::RunErrors(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "paper") == 0) return splinemesh::RunPaper(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "stages") == 0) return splinemesh::RunStages(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "local") == 0) return splinemesh::RunLocal(argc - 2, argv + 2);
  if (argc >= 2 && std::strcmp(argv[1], "embedded") == 0) return splinemesh::RunEmbedded(argc - 2, argv + 2);
  std::fprintf(stderr,
               "usage: splinemesh_bench tg [--meshes DIR] [--qp 8,10,12,14] [--repeat N] [--json FILE]\n"
               "       splinemesh_bench bspline [--meshes DIR] [--names a,b] [--bpv 2,3,4] [--patches N] [--grid N] [--stretch S] [--smoothing X]"
               " [--json FILE]\n"
               "       splinemesh_bench refine [--names a,b] [--qp 8,10] [--splits 0,2] [--control 0.25,1]"
               " [--sparse T] [--patches N] [--grid N]\n"
               "       splinemesh_bench nearlossless [--names a,b] [--qp 8,10,12]\n"
               "       splinemesh_bench subdivide IN OUT [--split K]\n"
               "       splinemesh_bench compare [--meshes DIR] [--out DIR] [--jobs N]\n"
               "       splinemesh_bench assets [--gltf DIR] [--tools DIR]\n"
               "       splinemesh_bench normals [--meshes DIR] [--qp 14] [--qn 10] [FILE ...]\n"
               "       splinemesh_bench local [--meshes DIR] [--ratios 1,1.5,2,3]\n"
               "       splinemesh_bench errors [--meshes DIR] [--names a,b] [--bpv 2,3,4,6] [--out DIR]\n"
               "       splinemesh_bench paper [--meshes DIR] [--names a,b] [--out docs/paper] [--jobs N] [--rates 2,3,4]\n"
               "       splinemesh_bench stages MESH [--mode tg|bspline] [--qp 12] [--bpv 3] [--repeat 3]\n"
               "       splinemesh_bench embedded [--meshes DIR] [--names a,b] [--bpv 4,6,8,12] [--from 1] [--splits 0]\n");
  return 2;
}
