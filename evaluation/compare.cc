// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "compare.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "baselines.h"
#include "geometry_choice.h"
#include "render.h"
#include "spectral.h"

namespace splinemesh {
namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string Fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// One run of one codec at one parameter; meshopt's job yields the raw and
// the zstd point from one encode.
struct Job {
  std::string codec;
  int parameter = 0;   // qp or bits
  double rate = 0;     // bpv (splinemesh, bspline)
};

double SectionBits(const StreamStats& s, const std::string& prefix) {
  double b = 0;
  for (const SectionSize& sec : s.sections) {
    if (sec.name.rfind(prefix, 0) == 0) b += 8.0 * double(sec.bytes);
  }
  return b;
}

// One Encode and Decode with `o` into p (times, bytes, the bits per vertex
// of connectivity and geometry, the decoded mesh) and its vertex and face
// maps.
Result<StreamStats> EncodeAndDecode(const Mesh& mesh, const EncodeOptions& o, ComparePoint* p,
                                    std::vector<uint32_t>* map, std::vector<uint32_t>* face_map) {
  const double nv = std::max<uint32_t>(1, mesh.num_vertices());
  const auto t0 = Clock::now();
  SM_ASSIGN_OR_RETURN(EncodedMesh e, Encode(mesh, o));
  const auto t1 = Clock::now();
  SM_ASSIGN_OR_RETURN(p->decoded, Decode(e.bytes.data(), e.bytes.size()));
  p->encode_ms = Ms(t0, t1);
  p->decode_ms = Ms(t1, Clock::now());
  p->bytes = e.bytes.size();
  const double conn = SectionBits(e.stats, "connectivity") + SectionBits(e.stats, "topology");
  p->connectivity_bpv = conn / nv;
  p->geometry_bpv = (8.0 * double(p->bytes) - conn) / nv;
  *map = std::move(e.vertex_map);
  *face_map = std::move(e.face_map);
  return std::move(e.stats);
}

Status RunJob(const Mesh& mesh, const Job& job, bool want_raw, bool want_zstd, std::vector<ComparePoint>* out) {
  const double nv = std::max<uint32_t>(1, mesh.num_vertices());
  ComparePoint p;
  p.codec = job.codec;
  std::vector<uint32_t> map;  // decoded vertex -> input vertex, where known
  std::vector<uint32_t> face_map;  // decoded face -> input face, where known
  bool no_map = false;
  size_t zstd_bytes = 0;  // meshopt
  bool measured = false;  // p.distortion already holds the stream's
  if (job.codec == "splinemesh" || job.codec == "bspline") {
    EncodeOptions o;
    o.mode = job.codec == "bspline" ? GeometryMode::kBspline : GeometryMode::kTg;
    o.target_bpv = job.rate;
    GeometryGoal goal;
    goal.auto_mode = job.codec == "splinemesh";
    p.parameter = "bpv=" + Fmt("%g", job.rate);
    const auto t0 = Clock::now();
    SM_ASSIGN_OR_RETURN(ChosenGeometry c, ChooseAndEncode(mesh, o, goal));
    p.encode_ms = Ms(t0, Clock::now());
    p.decode_ms = c.decode_ms;
    p.bytes = c.encoded.bytes.size();
    const double conn = SectionBits(c.encoded.stats, "connectivity") + SectionBits(c.encoded.stats, "topology");
    p.connectivity_bpv = conn / nv;
    p.geometry_bpv = (8.0 * double(p.bytes) - conn) / nv;
    p.note = c.options.mode == GeometryMode::kTg ? "tg qp " + std::to_string(c.options.position_bits) +
                                                       (c.options.tangent_ratio > 0 ? " local" : "")
                                                 : "bspline " + std::to_string(c.encoded.stats.bspline.patches) + "x" +
                                                       std::to_string(c.encoded.stats.bspline.grid) + "^2";
    p.decoded = std::move(c.decoded);
    map = std::move(c.encoded.vertex_map);
    face_map = std::move(c.encoded.face_map);
    // The rate control measured the stream already (same metric, same
    // samples, through the vertex map) when it chose between modes.
    if (!c.distortion.empty()) {
      p.distortion = c.distortion.back();
      measured = true;
    }
  } else if (job.codec == "paper") {
    // The paper's setting (its section 3): 50 patches of 24 x 24 control
    // points, degree 2, the control image's JPEG 2000 layers only.
    EncodeOptions o;
    o.mode = GeometryMode::kBspline;
    o.patches = kPaperPatches;
    o.grid = kPaperGrid;
    o.degree = 2;
    o.target_bpv = job.rate;
    p.parameter = "bpv=" + Fmt("%g", job.rate);
    SM_ASSIGN_OR_RETURN(const StreamStats stats, EncodeAndDecode(mesh, o, &p, &map, &face_map));
    p.note = "bspline " + std::to_string(stats.bspline.patches) + "x" + std::to_string(stats.bspline.grid) + "^2";
  } else if (job.codec == "tg") {
    EncodeOptions o;
    o.mode = GeometryMode::kTg;
    o.position_bits = job.parameter;
    p.parameter = "qp=" + std::to_string(job.parameter);
    SM_RETURN_IF_ERROR(EncodeAndDecode(mesh, o, &p, &map, &face_map).status());
  } else if (job.codec == "draco") {
    p.parameter = "qp=" + std::to_string(job.parameter);
    const auto t0 = Clock::now();
    const std::vector<uint8_t> bytes = DracoEncode(mesh, 10, job.parameter);
    const auto t1 = Clock::now();
    if (bytes.empty() || !DracoDecode(bytes, &p.decoded)) {
      return Internal("draco failed at qp " + std::to_string(job.parameter));
    }
    p.encode_ms = Ms(t0, t1);
    p.decode_ms = Ms(t1, Clock::now());
    p.bytes = bytes.size();
    // Draco renumbers the points and says nothing of the map: no per-vertex
    // normal comparison.
    no_map = true;
  } else if (job.codec == "meshopt") {
    p.parameter = "bits=" + std::to_string(job.parameter);
    const auto t0 = Clock::now();
    SM_ASSIGN_OR_RETURN(MeshoptEncoded e, MeshoptEncode(mesh, job.parameter));
    const auto t1 = Clock::now();
    SM_ASSIGN_OR_RETURN(p.decoded, MeshoptDecode(e));
    p.encode_ms = Ms(t0, t1);
    p.decode_ms = Ms(t1, Clock::now());
    p.bytes = e.bytes();
    p.connectivity_bpv = 8.0 * double(e.index_bytes.size()) / nv;
    p.geometry_bpv = 8.0 * double(e.vertex_bytes.size()) / nv;
    zstd_bytes = e.zstd_bytes;
    map = std::move(e.vertex_map);
  } else if (job.codec == "spectral") {
    // One job for the whole sweep (the eigenvectors are shared); only the
    // points no other point beats in both size and Hausdorff are kept.
    SM_ASSIGN_OR_RETURN(std::vector<SpectralPoint> sweep, SpectralSweep(mesh));
    std::vector<ComparePoint> all;
    for (SpectralPoint& s : sweep) {
      ComparePoint c;
      c.codec = "spectral";
      c.parameter = "keep=" + Fmt("%g", s.fraction) + ";bits=" + std::to_string(s.bits);
      c.bytes = s.bytes;
      c.bpv = 8.0 * double(s.bytes) / nv;
      c.connectivity_bpv = 8.0 * double(s.connectivity_bytes) / nv;
      c.geometry_bpv = 8.0 * double(s.bytes - s.connectivity_bytes) / nv;
      c.encode_ms = c.decode_ms = s.basis_ms;  // dominated by the eigenvectors, which a decoder recomputes
      c.note = "partition and eigenvectors " + Fmt("%.0f", s.basis_ms) + " ms, shared by the sweep";
      SM_ASSIGN_OR_RETURN(c.distortion, MeasureDistortion(mesh, s.decoded));
      c.decoded = std::move(s.decoded);
      all.push_back(std::move(c));
    }
    std::sort(all.begin(), all.end(), [](const ComparePoint& a, const ComparePoint& b) { return a.bytes < b.bytes; });
    double best = std::numeric_limits<double>::infinity();
    for (ComparePoint& c : all) {
      if (c.distortion.hausdorff < best) {
        best = c.distortion.hausdorff;
        out->push_back(std::move(c));
      }
    }
    return Status::Ok();
  } else {
    return InvalidArgument("unknown codec " + job.codec);
  }
  DistortionOptions dopt;
  if (!map.empty()) dopt.vertex_map = &map;
  if (!face_map.empty()) dopt.face_map = &face_map;  // bounds the searches; the same figures
  if (!measured) {
    SM_ASSIGN_OR_RETURN(p.distortion, MeasureDistortion(mesh, p.decoded, dopt));
  }
  if (no_map) p.distortion.normal_angle = -1;
  p.bpv = 8.0 * double(p.bytes) / nv;
  if (job.codec == "meshopt") {
    // Both points from one encode and one measurement.
    if (want_zstd) {
      ComparePoint z = p;
      z.codec = "meshopt+zstd";
      z.bytes = zstd_bytes;
      z.bpv = 8.0 * double(z.bytes) / nv;
      z.connectivity_bpv = z.geometry_bpv = -1;  // one zstd frame for both buffers
      z.note = "zstd -19 over both buffers";
      out->push_back(std::move(z));
    }
    if (!want_raw) return Status::Ok();
  }
  out->push_back(std::move(p));
  return Status::Ok();
}

// A baseline's bytes at our error and our saving, as the table, the page and
// the JSON say it (see CompareSaving for the negative codes).
std::string SavingCell(double baseline_bytes, double saving) {
  if (baseline_bytes == -2) return "better everywhere";
  if (baseline_bytes < 0) return "never reaches it";
  return Fmt("%.0f", baseline_bytes) + " (" + Fmt("%+.0f%%", 100 * saving) + ")";
}

// One metric's savings table (stdout and the page): our error's column and
// where CompareSaving keeps the baselines' bytes and our saving.
struct SavingColumns {
  const char* label;
  double CompareSaving::*ours;
  double scale;         // our error as shown: ours * scale ...
  const char* format;   // ... in this format
  std::vector<double> CompareSaving::*bytes;
  std::vector<double> CompareSaving::*saving;

  std::string Ours(const CompareSaving& s) const { return Fmt(format, scale * (s.*ours)); }
  std::string Cell(const CompareSaving& s, size_t i) const { return SavingCell((s.*bytes)[i], (s.*saving)[i]); }
};
const SavingColumns kHausdorffColumns{"Hausdorff %", &CompareSaving::ours_hausdorff, 100, "%.4f",
                                      &CompareSaving::baseline_bytes, &CompareSaving::saving};
const SavingColumns kVisualColumns{"normal deviation °", &CompareSaving::ours_normal_deviation, 1, "%.2f",
                                   &CompareSaving::baseline_bytes_visual, &CompareSaving::saving_visual};

void TextSavings(const CompareResult& r, const SavingColumns& c, std::ostream& o) {
  o << "| bpv | ours bytes | " << c.label << " |";
  for (const std::string& codec : r.savings[0].codecs) o << " " << codec << " |";
  o << "\n|---|---|---|";
  for (size_t i = 0; i < r.savings[0].codecs.size(); ++i) o << "---|";
  o << "\n";
  for (const CompareSaving& s : r.savings) {
    o << "| " << Fmt("%g", s.rate) << " | " << s.ours_bytes << " | " << c.Ours(s) << " |";
    for (size_t i = 0; i < s.codecs.size(); ++i) o << " " << c.Cell(s, i) << " |";
    o << "\n";
  }
}

std::vector<const ComparePoint*> Sweep(const CompareResult& r, const std::string& codec) {
  std::vector<const ComparePoint*> s;
  for (const ComparePoint& p : r.points) {
    if (p.codec == codec) s.push_back(&p);
  }
  return s;
}

}  // namespace

std::vector<const ComparePoint*> MeasuredSweep(const CompareResult& r, const std::string& codec) {
  std::vector<const ComparePoint*> s;
  for (const ComparePoint* p : Sweep(r, codec)) {
    if (p->bytes > 0) s.push_back(p);
  }
  std::stable_sort(s.begin(), s.end(), [](const ComparePoint* a, const ComparePoint* b) { return a->bytes < b->bytes; });
  return s;
}

namespace {

std::vector<std::string> CodecsIn(const CompareResult& r) {
  std::vector<std::string> out;
  for (const std::string& c : KnownCompareCodecs()) {
    if (!Sweep(r, c).empty()) out.push_back(c);
  }
  return out;
}

}  // namespace

std::vector<std::string> AllCompareCodecs() {
  return {"splinemesh", "bspline", "tg", "draco", "meshopt", "meshopt+zstd", "spectral"};
}

std::vector<std::string> KnownCompareCodecs() {
  std::vector<std::string> known = AllCompareCodecs();
  known.insert(known.begin() + 2, "paper");
  return known;
}

double BytesAtHausdorff(const std::vector<const ComparePoint*>& sweep, double hausdorff) {
  return BytesAtError(sweep, hausdorff, ErrorMetric::kHausdorff);
}

double BytesAtError(const std::vector<const ComparePoint*>& sweep_in, double error, ErrorMetric metric) {
  std::vector<const ComparePoint*> sweep = sweep_in;
  std::sort(sweep.begin(), sweep.end(), [](const ComparePoint* a, const ComparePoint* b) { return a->bytes < b->bytes; });
  if (sweep.empty() || !(error > 0)) return -1;
  auto e = [metric](const ComparePoint* p) {
    const Distortion& d = p->distortion;
    return std::log(std::max(metric == ErrorMetric::kRms                ? d.rms
                             : metric == ErrorMetric::kNormalDeviation ? d.normal_deviation
                                                                       : d.hausdorff,
                             1e-12));
  };
  const double target = std::log(error);
  bool any_above = false;
  for (size_t i = 0; i < sweep.size(); ++i) {
    if (e(sweep[i]) > target) any_above = true;
  }
  if (!any_above) return -2;  // better than that everywhere in its sweep
  // The first crossing from above to at-or-below the target.
  for (size_t i = 0; i + 1 < sweep.size(); ++i) {
    const double e0 = e(sweep[i]), e1 = e(sweep[i + 1]);
    if (e0 > target && e1 <= target) {
      const double t = (e0 - target) / (e0 - e1);
      return double(sweep[i]->bytes) + t * (double(sweep[i + 1]->bytes) - double(sweep[i]->bytes));
    }
  }
  return -1;
}

Result<CompareResult> RunCompare(const Mesh& mesh, const CompareOptions& options) {
  if (mesh.num_faces() == 0) return InvalidArgument("compare: the mesh has no triangles");
  const std::vector<std::string> all = KnownCompareCodecs();
  for (const std::string& c : options.codecs) {
    if (std::find(all.begin(), all.end(), c) == all.end()) {
      return InvalidArgument("compare: unknown codec '" + c +
                             "' (known: splinemesh, bspline, paper, tg, draco, meshopt, meshopt+zstd, spectral)");
    }
  }
  for (double r : options.rates) {
    if (!(r > 0) || r > 1000) return InvalidArgument("compare: rates must be bits per vertex in (0, 1000]");
  }
  auto wants = [&](const std::string& c) {
    return std::find(options.codecs.begin(), options.codecs.end(), c) != options.codecs.end();
  };
  std::vector<Job> jobs;
  for (const std::string& c : {std::string("splinemesh"), std::string("bspline"), std::string("paper")}) {
    if (!wants(c)) continue;
    for (double r : options.rates) jobs.push_back({c, 0, r});
  }
  if (wants("tg")) {
    for (int q = 3; q <= 16; ++q) jobs.push_back({"tg", q, 0});
  }
  if (wants("draco")) {
    for (int q = 3; q <= 16; ++q) jobs.push_back({"draco", q, 0});
  }
  if (wants("meshopt") || wants("meshopt+zstd")) {
    for (int b = 4; b <= 16; ++b) jobs.push_back({"meshopt", b, 0});
  }
  // The longest job first, so that it overlaps the others.
  if (wants("spectral")) jobs.insert(jobs.begin(), Job{"spectral", 0, 0});
  std::vector<std::vector<ComparePoint>> results(jobs.size());
  std::vector<std::string> errors(jobs.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&]() {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      Status s = RunJob(mesh, jobs[i], wants("meshopt"), wants("meshopt+zstd"), &results[i]);
      if (!s.ok()) errors[i] = s.message();
      const size_t d = ++done;
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        const Job& j = jobs[i];
        options.progress(d, jobs.size(),
                         j.codec + " " + (j.rate > 0 ? "bpv=" + Fmt("%g", j.rate) : std::to_string(j.parameter)));
      }
    }
  };
  const int n = std::clamp(options.jobs, 1, 64);
  std::vector<std::thread> threads;
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();

  CompareResult r;
  r.vertices = mesh.num_vertices();
  r.faces = mesh.num_faces();
  for (size_t i = 0; i < jobs.size(); ++i) {
    for (ComparePoint& p : results[i]) r.points.push_back(std::move(p));
    if (!errors[i].empty()) {
      // A rate a mode cannot reach is a fact about the mesh, not a failure.
      ComparePoint miss;
      miss.codec = jobs[i].codec;
      miss.parameter = jobs[i].rate > 0 ? "bpv=" + Fmt("%g", jobs[i].rate) : std::to_string(jobs[i].parameter);
      miss.note = "failed: " + errors[i];
      miss.bytes = 0;
      r.points.push_back(std::move(miss));
    }
  }
  // Failed runs keep their row (bytes 0, note) but take no part in sweeps.
  std::vector<ComparePoint> ok, failed;
  for (ComparePoint& p : r.points) (p.bytes > 0 ? ok : failed).push_back(std::move(p));
  std::stable_sort(ok.begin(), ok.end(), [&all](const ComparePoint& a, const ComparePoint& b) {
    const auto ia = std::find(all.begin(), all.end(), a.codec), ib = std::find(all.begin(), all.end(), b.codec);
    return ia != ib ? ia < ib : a.bytes < b.bytes;
  });
  r.points = std::move(ok);
  for (ComparePoint& p : failed) r.points.push_back(std::move(p));

  const std::string ours = wants("splinemesh") ? "splinemesh" : (wants("bspline") ? "bspline" : "");
  if (!ours.empty()) {
    for (double rate : options.rates) {
      const ComparePoint* mine = nullptr;
      for (const ComparePoint& p : r.points) {
        if (p.codec == ours && p.bytes > 0 && p.parameter == "bpv=" + Fmt("%g", rate)) mine = &p;
      }
      if (mine == nullptr) continue;
      CompareSaving s;
      s.rate = rate;
      s.ours_bytes = mine->bytes;
      s.ours_hausdorff = mine->distortion.hausdorff;
      s.ours_rms = mine->distortion.rms;
      s.ours_normal_deviation = mine->distortion.normal_deviation;
      for (const std::string& c : CodecsIn(r)) {
        if (c == ours || c == "bspline" || c == "splinemesh") continue;
        const std::vector<const ComparePoint*> sweep = MeasuredSweep(r, c);
        const double b = BytesAtHausdorff(sweep, s.ours_hausdorff);
        s.codecs.push_back(c);
        s.baseline_bytes.push_back(b);
        s.saving.push_back(b > 0 ? 1.0 - double(s.ours_bytes) / b : std::numeric_limits<double>::quiet_NaN());
        const double br = BytesAtError(sweep, s.ours_rms, ErrorMetric::kRms);
        s.baseline_bytes_rms.push_back(br);
        s.saving_rms.push_back(br > 0 ? 1.0 - double(s.ours_bytes) / br : std::numeric_limits<double>::quiet_NaN());
        const double bv = BytesAtError(sweep, s.ours_normal_deviation, ErrorMetric::kNormalDeviation);
        s.baseline_bytes_visual.push_back(bv);
        s.saving_visual.push_back(bv > 0 ? 1.0 - double(s.ours_bytes) / bv : std::numeric_limits<double>::quiet_NaN());
      }
      r.savings.push_back(std::move(s));
    }
  }
  return r;
}

std::string CompareTable(const CompareResult& r) {
  std::ostringstream o;
  const std::string attributes = r.attributes.empty() ? "" : "\n" + AttributeTable(r.attributes, r.attribute_vertices);
  if (r.savings.empty()) return "no rate of ours to compare at\n" + attributes;
  o << "Bytes each codec needs for our symmetric Hausdorff error (and our saving):\n";
  TextSavings(r, kHausdorffColumns, o);
  o << "\nThe same at our normal deviation (the visual metric: mean angle between shading normals):\n";
  TextSavings(r, kVisualColumns, o);
  o << attributes;
  return o.str();
}

namespace {

json PointJson(const ComparePoint& p) {
  json j = {{"codec", p.codec}, {"parameter", p.parameter}, {"bytes", p.bytes}};
  if (p.bytes == 0) {
    j["note"] = p.note;
    return j;
  }
  j["bits_per_vertex"] = p.bpv;
  j["connectivity_bits_per_vertex"] = p.connectivity_bpv >= 0 ? json(p.connectivity_bpv) : json(nullptr);
  j["geometry_bits_per_vertex"] = p.geometry_bpv >= 0 ? json(p.geometry_bpv) : json(nullptr);
  j["hausdorff"] = p.distortion.hausdorff;
  j["mean"] = p.distortion.mean;
  j["rms"] = p.distortion.rms;
  j["psnr"] = std::isfinite(p.distortion.psnr) ? json(p.distortion.psnr) : json(nullptr);
  j["normal_angle_degrees"] = p.distortion.normal_angle >= 0 ? json(p.distortion.normal_angle) : json(nullptr);
  j["normal_deviation_degrees"] = p.distortion.normal_deviation;
  j["encode_ms"] = p.encode_ms;
  j["decode_ms"] = p.decode_ms;
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

std::string Csv(double x) { return x >= 0 && std::isfinite(x) ? Fmt("%.9g", x) : ""; }

std::string HtmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

void HtmlSavings(const CompareResult& r, const SavingColumns& c, std::ostream& h) {
  h << "<table><tr><th>bpv</th><th>ours (bytes)</th><th>" << c.label << "</th>";
  if (!r.savings.empty()) {
    for (const std::string& codec : r.savings[0].codecs) h << "<th>" << HtmlEscape(codec) << " bytes (saving)</th>";
  }
  h << "</tr>\n";
  for (const CompareSaving& s : r.savings) {
    h << "<tr><td>" << Fmt("%g", s.rate) << "</td><td>" << s.ours_bytes << "</td><td>" << c.Ours(s) << "</td>";
    for (size_t i = 0; i < s.codecs.size(); ++i) h << "<td>" << c.Cell(s, i) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
}

// For each of our rates, each codec's point closest to our size (in log).
std::vector<std::pair<double, std::vector<const ComparePoint*>>> RenderSets(const CompareResult& r) {
  std::vector<std::pair<double, std::vector<const ComparePoint*>>> out;
  const std::string ours = !Sweep(r, "splinemesh").empty() ? "splinemesh" : "bspline";
  for (const ComparePoint* mine : Sweep(r, ours)) {
    if (mine->bytes == 0) continue;
    std::vector<const ComparePoint*> set = {mine};
    for (const std::string& c : CodecsIn(r)) {
      if (c == ours) continue;
      const ComparePoint* best = nullptr;
      for (const ComparePoint* p : MeasuredSweep(r, c)) {
        const double d = std::abs(std::log(double(p->bytes) / double(mine->bytes)));
        if (best == nullptr || d < std::abs(std::log(double(best->bytes) / double(mine->bytes)))) best = p;
      }
      if (best) set.push_back(best);
    }
    out.emplace_back(mine->bpv, set);
  }
  return out;
}

std::string Slug(const ComparePoint& p) {
  std::string s = p.codec + "_" + p.parameter;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

}  // namespace

Status WriteCompareOutputs(const CompareResult& r, const Mesh& mesh, const std::string& dir,
                           std::vector<std::string>* notes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "renders", ec);
  if (ec) return InvalidArgument("cannot create " + dir + ": " + ec.message());

  // results.json
  json points = json::array(), savings = json::array();
  for (const ComparePoint& p : r.points) points.push_back(PointJson(p));
  for (const CompareSaving& s : r.savings) {
    json row = {{"bits_per_vertex", s.rate},
                {"ours_bytes", s.ours_bytes},
                {"ours_hausdorff", s.ours_hausdorff},
                {"ours_rms", s.ours_rms},
                {"ours_normal_deviation_degrees", s.ours_normal_deviation}};
    json per = json::object();
    for (size_t i = 0; i < s.codecs.size(); ++i) {
      per[s.codecs[i]] = {{"bytes_at_equal_hausdorff", s.baseline_bytes[i] > 0 ? json(s.baseline_bytes[i]) : json(nullptr)},
                          {"saving", std::isfinite(s.saving[i]) ? json(s.saving[i]) : json(nullptr)},
                          {"bytes_at_equal_rms",
                           s.baseline_bytes_rms[i] > 0 ? json(s.baseline_bytes_rms[i]) : json(nullptr)},
                          {"saving_at_equal_rms", std::isfinite(s.saving_rms[i]) ? json(s.saving_rms[i]) : json(nullptr)},
                          {"bytes_at_equal_normal_deviation",
                           s.baseline_bytes_visual[i] > 0 ? json(s.baseline_bytes_visual[i]) : json(nullptr)},
                          {"saving_at_equal_normal_deviation",
                           std::isfinite(s.saving_visual[i]) ? json(s.saving_visual[i]) : json(nullptr)},
                          {"note", s.baseline_bytes[i] == -2   ? "better than our error over its whole sweep"
                                   : s.baseline_bytes[i] < 0 ? "never reaches our error"
                                                             : ""}};
    }
    row["baselines"] = per;
    savings.push_back(row);
  }
  json doc = {{"input", r.input},
                    {"vertices", r.vertices},
                    {"faces", r.faces},
                    {"metric", "symmetric Hausdorff, mean and RMS surface distance relative to the input's bounding-box "
                               "diagonal (metrics/, Embree, area-uniform samples plus vertices)"},
                    {"points", points},
                    {"savings_at_equal_hausdorff", savings}};
  if (!r.attributes.empty()) {
    json runs = json::array();
    auto opt = [](double x) { return x >= 0 ? json(x) : json(nullptr); };
    for (const AttributeRun& a : r.attributes) {
      json parts = json::array();
      for (const AttributeRun::Part& p : a.parts) {
        parts.push_back({{"attribute", p.attribute},
                         {"bytes", p.bytes},
                         {"bits_per_vertex", 8.0 * double(p.bytes) / std::max(1u, r.attribute_vertices)},
                         {"predictor", p.predictor}});
      }
      runs.push_back({{"codec", a.codec},
                      {"parameter", a.parameter},
                      {"bytes", a.bytes},
                      {"attributes", parts},
                      {"normal_max_degrees", opt(a.errors.normal_max)},
                      {"normal_mean_degrees", opt(a.errors.normal_mean)},
                      {"uv_max", opt(a.errors.uv_max)},
                      {"uv_mean", opt(a.errors.uv_mean)},
                      {"color_max", opt(a.errors.color_max)},
                      {"note", a.note}});
    }
    doc["attributes"] = {{"vertices", r.attribute_vertices},
                                 {"metric", "errors against the input, each decoded vertex matched with the input "
                                            "vertices nearest to it; UV error in units of the largest UV range side"},
                                 {"runs", runs}};
  }
  {
    std::ofstream f(fs::path(dir) / "results.json");
    f << doc.dump(1) << "\n";
    if (!f) return InvalidArgument("cannot write " + dir + "/results.json");
  }
  // results.csv
  {
    std::ofstream f(fs::path(dir) / "results.csv");
    f << "codec,parameter,bytes,bits_per_vertex,connectivity_bits_per_vertex,geometry_bits_per_vertex,hausdorff,mean,"
         "rms,psnr,normal_angle_degrees,normal_deviation_degrees,encode_ms,decode_ms,note\n";
    for (const ComparePoint& p : r.points) {
      std::string note = p.note;
      std::replace(note.begin(), note.end(), ',', ';');
      std::replace(note.begin(), note.end(), '"', '\'');
      if (p.bytes == 0) {
        f << p.codec << "," << p.parameter << ",0,,,,,,,,,,,,\"" << note << "\"\n";
        continue;
      }
      f << p.codec << "," << p.parameter << "," << p.bytes << "," << Csv(p.bpv) << "," << Csv(p.connectivity_bpv) << ","
        << Csv(p.geometry_bpv) << "," << Csv(p.distortion.hausdorff) << "," << Csv(p.distortion.mean) << ","
        << Csv(p.distortion.rms) << "," << Csv(p.distortion.psnr) << "," << Csv(p.distortion.normal_angle) << ","
        << Csv(p.distortion.normal_deviation) << ","
        << Csv(p.encode_ms) << "," << Csv(p.decode_ms) << ",\"" << note << "\"\n";
    }
    if (!f) return InvalidArgument("cannot write " + dir + "/results.csv");
  }
  // Plot data and script; gnuplot draws rd.png and rd.svg.
  const std::vector<std::string> codecs = CodecsIn(r);
  {
    std::ofstream gp(fs::path(dir) / "rd.gp");
    for (const std::string& c : codecs) {
      std::ofstream d(fs::path(dir) / ("rd_" + c + ".dat"));
      d << "# bpv hausdorff% rms% normal_deviation_degrees\n";
      for (const ComparePoint* p : MeasuredSweep(r, c)) {
        d << p->bpv << " " << 100 * p->distortion.hausdorff << " " << 100 * p->distortion.rms << " "
          << p->distortion.normal_deviation << "\n";
      }
    }
    auto plots = [&](int column) {
      std::string s = "plot ";
      for (size_t i = 0; i < codecs.size(); ++i) {
        s += std::string(i ? ", " : "") + "'rd_" + codecs[i] + ".dat' using 1:" + std::to_string(column) +
             " with linespoints lw 2 pt " + std::to_string(int(i) + 4) + " title '" + codecs[i] + "'";
      }
      return s + "\n";
    };
    const std::string body = "set multiplot layout 1,3 title 'rate-distortion'\n"
                             "set logscale y\nset grid\nset key top right\nset xlabel 'bits per vertex'\n"
                             "set xrange [0:*]\n"
                             "set ylabel 'symmetric Hausdorff (% of diagonal)'\n" + plots(2) +
                             "set ylabel 'RMS (% of diagonal)'\n" + plots(3) +
                             "set ylabel 'normal deviation (degrees)'\n" + plots(4) + "unset multiplot\n";
    gp << "set terminal pngcairo size 2000,600 font ',11'\nset output 'rd.png'\n" << body;
    gp << "set terminal svg size 2000,600 dynamic font ',11'\nset output 'rd.svg'\n" << body;
  }
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    notes->push_back("gnuplot not found (apt-get install gnuplot-nox): rd.png and rd.svg not drawn; rd.gp is there");
  } else {
    const std::string cmd = "cd '" + dir + "' && gnuplot rd.gp > gnuplot.log 2>&1";
    if (std::system(cmd.c_str()) != 0) notes->push_back("gnuplot failed; see " + dir + "/gnuplot.log");
  }
  // Renders: the input, then each rate of ours with every codec's closest
  // point, all from the same camera at kSize pixels, and each with a crop
  // of detail (the same camera, kZoom times narrower) below it.
  const Camera cam = CameraFor(mesh);
  Camera zoom = cam;
  constexpr int kSize = 800;
  constexpr double kZoom = 4;
  zoom.fov_degrees = cam.fov_degrees / kZoom;
  auto render_pair = [&](const Mesh& m, const std::string& stem, const std::vector<std::string>& label,
                         Image* whole) -> Status {
    SM_ASSIGN_OR_RETURN(*whole, RenderMesh(m, cam, kSize, kSize));
    SM_RETURN_IF_ERROR(DrawLabel(whole, label));
    SM_RETURN_IF_ERROR(WritePng((fs::path(dir) / "renders" / (stem + ".png")).string(), *whole));
    SM_ASSIGN_OR_RETURN(Image detail, RenderMesh(m, zoom, kSize / 2, kSize / 2));
    return WritePng((fs::path(dir) / "renders" / (stem + "_detail.png")).string(), detail);
  };
  Image original;
  SM_RETURN_IF_ERROR(render_pair(
      mesh, "original", {"original", std::to_string(r.vertices) + " vertices, " + std::to_string(r.faces) + " triangles"},
      &original));
  auto figure = [](const std::string& stem, const std::string& caption) {
    return "<figure><img src='renders/" + stem + ".png' width=400><br><img src='renders/" + stem +
           "_detail.png' width=200 alt='detail'><figcaption>" + caption + "</figcaption></figure>\n";
  };
  const auto sets = RenderSets(r);
  std::ostringstream figures;
  for (const auto& [bpv, set] : sets) {
    figures << "<h3>" << Fmt("%.2f", bpv) << " bits per vertex</h3>\n<div class=row>\n" << figure("original", "original");
    std::vector<Image> row = {original};
    for (const ComparePoint* p : set) {
      row.emplace_back();
      SM_RETURN_IF_ERROR(render_pair(p->decoded, Slug(*p),
                                     {p->codec + " " + p->parameter + (p->note.empty() ? "" : " (" + p->note + ")"),
                                      std::to_string(p->bytes) + " B, " + Fmt("%.2f", p->bpv) + " bpv",
                                      "Hausdorff " + Fmt("%.3f", 100 * p->distortion.hausdorff) + "%, RMS " +
                                          Fmt("%.4f", 100 * p->distortion.rms) + "%",
                                      "normal deviation " + Fmt("%.2f", p->distortion.normal_deviation) + "°"},
                                     &row.back()));
      figures << figure(Slug(*p), HtmlEscape(p->codec) + " " + HtmlEscape(p->parameter) + "<br>" +
                                      std::to_string(p->bytes) + " B, " + Fmt("%.2f", p->bpv) + " bpv<br>Hausdorff " +
                                      Fmt("%.3f", 100 * p->distortion.hausdorff) + "%, RMS " +
                                      Fmt("%.4f", 100 * p->distortion.rms) + "%<br>normal deviation " +
                                      Fmt("%.2f", p->distortion.normal_deviation) + "°");
    }
    figures << "</div>\n";
    SM_RETURN_IF_ERROR(
        WritePng((fs::path(dir) / "renders" / ("side_by_side_" + Fmt("%.2f", bpv) + "bpv.png")).string(), SideBySide(row)));
  }
  // index.html
  {
    std::ofstream h(fs::path(dir) / "index.html");
    h << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>splinemesh compare: " << HtmlEscape(r.input)
      << "</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}.row{display:flex;flex-wrap:wrap;gap:6px}"
         "figure{margin:0}figcaption{font-size:80%;text-align:center}</style></head><body>\n";
    h << "<h1>splinemesh compare</h1>\n<p>" << HtmlEscape(r.input) << ": " << r.vertices << " vertices, " << r.faces
      << " triangles. Errors are relative to the input's bounding-box diagonal (symmetric Hausdorff, mean and RMS "
         "surface distance).</p>\n";
    h << "<h2>Our saving at equal Hausdorff error</h2>\n";
    HtmlSavings(r, kHausdorffColumns, h);
    h << "<h2>Our saving at equal normal deviation</h2>\n<p>The visual metric: the mean angle between the "
         "shading normals of each surface point and of its closest point on the other surface (noise that the "
         "distances barely see shows here, and in the renders).</p>\n";
    HtmlSavings(r, kVisualColumns, h);
    h << "<h2>Rate-distortion</h2>\n<img src='rd.png' width='100%' alt='rate-distortion plot'>\n";
    if (!r.attributes.empty()) {
      h << "<h2>Attributes</h2>\n<p>Each codec with the input's normals, texture coordinates and colours ("
        << r.attribute_vertices << " vertices, seams kept), at gltf-transform's Draco precisions. Errors against "
           "the input; UV error in units of the largest UV range side.</p>\n<table><tr><th>codec</th><th>settings</th>"
           "<th>stream bytes</th><th>attribute</th><th>bytes</th><th>bpv</th><th>prediction</th>"
           "<th>normal max / mean</th><th>UV max / mean</th><th>colour max</th></tr>\n";
      for (const AttributeRun& a : r.attributes) {
        const size_t rows = std::max<size_t>(1, a.parts.size());
        for (size_t i = 0; i < rows; ++i) {
          h << "<tr>";
          if (i == 0) {
            h << "<td rowspan=" << rows << ">" << HtmlEscape(a.codec) << "</td><td rowspan=" << rows << ">"
              << HtmlEscape(a.parameter) << "</td><td rowspan=" << rows << ">"
              << (a.bytes ? std::to_string(a.bytes) : HtmlEscape(a.note)) << "</td>";
          }
          if (i < a.parts.size()) {
            const AttributeRun::Part& p = a.parts[i];
            h << "<td>" << HtmlEscape(p.attribute) << "</td><td>" << p.bytes << "</td><td>"
              << Fmt("%.2f", 8.0 * double(p.bytes) / std::max(1u, r.attribute_vertices)) << "</td><td>"
              << HtmlEscape(p.predictor) << "</td>";
          } else {
            h << "<td></td><td></td><td></td><td></td>";
          }
          if (i == 0) {
            const AttributeErrors& e = a.errors;
            h << "<td rowspan=" << rows << ">"
              << (e.normal_max >= 0 ? Fmt("%.3f°", e.normal_max) + " / " + Fmt("%.3f°", e.normal_mean) : "—")
              << "</td><td rowspan=" << rows << ">"
              << (e.uv_max >= 0 ? Fmt("%.6f", e.uv_max) + " / " + Fmt("%.6f", e.uv_mean) : "—")
              << "</td><td rowspan=" << rows << ">" << (e.color_max >= 0 ? Fmt("%.4f", e.color_max) : "—") << "</td>";
          }
          h << "</tr>\n";
        }
      }
      h << "</table>\n";
    }
    h << "<h2>Renders at the same rate</h2>\n" << figures.str();
    h << "<h2>All runs</h2>\n<table><tr><th>codec</th><th>parameter</th><th>bytes</th><th>bpv</th><th>Hausdorff %</th>"
         "<th>mean %</th><th>RMS %</th><th>PSNR dB</th><th>normal dev. °</th><th>encode ms</th><th>decode ms</th>"
         "<th>note</th></tr>\n";
    for (const ComparePoint& p : r.points) {
      h << "<tr><td>" << HtmlEscape(p.codec) << "</td><td>" << HtmlEscape(p.parameter) << "</td><td>" << p.bytes << "</td>";
      if (p.bytes > 0) {
        h << "<td>" << Fmt("%.3f", p.bpv) << "</td><td>" << Fmt("%.4f", 100 * p.distortion.hausdorff) << "</td><td>"
          << Fmt("%.5f", 100 * p.distortion.mean) << "</td><td>" << Fmt("%.5f", 100 * p.distortion.rms) << "</td><td>"
          << Fmt("%.2f", p.distortion.psnr) << "</td><td>" << Fmt("%.2f", p.distortion.normal_deviation) << "</td><td>"
          << Fmt("%.1f", p.encode_ms) << "</td><td>"
          << Fmt("%.1f", p.decode_ms) << "</td>";
      } else {
        h << "<td></td><td></td><td></td><td></td><td></td><td></td><td></td><td></td>";
      }
      h << "<td style='text-align:left'>" << HtmlEscape(p.note) << "</td></tr>\n";
    }
    h << "</table>\n<p>Results: <a href='results.json'>results.json</a>, <a href='results.csv'>results.csv</a>; "
         "plot: <a href='rd.svg'>rd.svg</a>.</p>\n</body></html>\n";
    if (!h) return InvalidArgument("cannot write " + dir + "/index.html");
  }
  return Status::Ok();
}

}  // namespace splinemesh
