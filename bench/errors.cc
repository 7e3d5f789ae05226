// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Where the error of mode bspline comes from (issue 14, must-have 3), per
// mesh, next to spectral coding at the same size:
//  - the fit floor (control points at full precision) of the automatic
//    layout, and of finer grids and more patches: what the representation
//    (connectivity-only parameterization, grid, patch count) allows;
//  - at each rate, the share of the error that the control points' coding
//    (quantization and JPEG 2000) adds to that floor;
//  - the vertex error split into its part along the input's normal (what
//    moves the surface) and its tangential part (vertices sliding along the
//    surface: the decoder samples each patch at the connectivity's (u, v),
//    not at the input's foot points);
//  - the vertex error on the seams between patches (vertices the decoder
//    averages over two or more wedges) against inside the patches;
//  - renders coloured by vertex error, ours next to spectral coding's.
#include "errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "bench_util.h"
#include "distortion.h"
#include "render.h"
#include "scale.h"
#include "spectral.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {
namespace {

namespace fs = std::filesystem;

// Per-vertex errors of a decoded mesh against the input (decoded vertex i
// is input vertex map[i], or i without a map), relative to the diagonal.
struct VertexErrors {
  std::vector<double> total;          // per input vertex, -1 where no decoded vertex lands
  double rms_normal = 0, rms_tangential = 0, rms = 0, max = 0;
};

VertexErrors MeasureVertexErrors(const Mesh& input, const std::vector<double>& normals, const Mesh& decoded,
                                 const std::vector<uint32_t>* map, double diagonal) {
  VertexErrors e;
  e.total.assign(input.num_vertices(), -1);
  double sn = 0, st = 0;
  size_t n = 0;
  for (uint32_t i = 0; i < decoded.num_vertices(); ++i) {
    const uint32_t v = map != nullptr ? (*map)[i] : i;
    double d[3], along = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = (double(decoded.positions[3 * size_t(i) + k]) - input.positions[3 * size_t(v) + k]) / diagonal;
      along += d[k] * normals[3 * size_t(v) + k];
    }
    const double all2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    sn += along * along;
    st += std::max(0.0, all2 - along * along);
    e.total[v] = std::sqrt(all2);
    e.max = std::max(e.max, e.total[v]);
    ++n;
  }
  if (n > 0) {
    e.rms_normal = std::sqrt(sn / double(n));
    e.rms_tangential = std::sqrt(st / double(n));
    e.rms = std::sqrt((sn + st) / double(n));
  }
  return e;
}

struct Encoded {
  EncodedMesh enc;
  Mesh decoded;
  Distortion distortion;
};

Status EncodeAndMeasure(const Mesh& mesh, const EncodeOptions& o, Encoded* out) {
  SM_ASSIGN_OR_RETURN(out->enc, Encode(mesh, o));
  SM_ASSIGN_OR_RETURN(out->decoded, Decode(out->enc.bytes.data(), out->enc.bytes.size()));
  DistortionOptions d;
  d.vertex_map = &out->enc.vertex_map;
  SM_ASSIGN_OR_RETURN(out->distortion, MeasureDistortion(mesh, out->decoded, d));
  return Status::Ok();
}

// The colours of per-vertex errors on a heat scale from 0 to `scale`.
std::vector<float> ErrorColors(const std::vector<double>& errors, double scale) {
  std::vector<float> rgb(errors.size() * 3, 0.5f);
  for (size_t i = 0; i < errors.size(); ++i) {
    if (errors[i] >= 0) HeatColor(errors[i] / scale, &rgb[3 * i]);
  }
  return rgb;
}

}  // namespace

int RunErrors(int argc, char** argv) {
  std::string dir = "../shared/meshes", out;
  std::vector<std::string> names;
  std::vector<double> rates = {2, 3, 4, 6};
  std::vector<std::string> figures = {"stanford-bunny", "homer", "fandisk"};
  double figure_bpv = 3;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--names" && i + 1 < argc) names = SplitCommas(argv[++i]);
    else if (a == "--bpv" && i + 1 < argc) rates = ParseDoubles(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--figures" && i + 1 < argc) figures = SplitCommas(argv[++i]);
    else if (a == "--figure-bpv" && i + 1 < argc) figure_bpv = std::stod(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<std::string> files = MeshFiles(dir, names);
  if (files.empty()) return 1;
  if (!out.empty()) fs::create_directories(out);
  std::string floors =
      "### Fit floors (control points at full precision), Hausdorff % (RMS %)\n\n"
      "The fit's error at the vertices (RMS and largest, % of the diagonal, control points unquantized) on the "
      "format's map, which sees the connectivity only, and on a map whose stretch steps see the input's triangles "
      "(`EncodeOptions::measure_geometric_map`; no decoder could recompute it); then the surface floors of the "
      "automatic layout and of finer grids and more patches.\n\n"
      "| mesh | vertices | layout | fit at the vertices | on the geometric map | floor | grid x1.5 | grid x2 | "
      "patches x4 |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string rows =
      "### At each rate: the coding's share and the vertex error's parts\n\n"
      "Hausdorff and RMS surface distance (%); `coding`: the share of the squared RMS that the control points' "
      "coding adds to the floor's; vertex error RMS (% of the diagonal) along the input normal and across it "
      "(tangential); seams: vertex RMS on the seams between patches and inside them, and the seams' share of the "
      "vertices and of the 1% largest vertex errors (of the vertices on patches); spectral coding: its point of "
      "smallest Hausdorff error at no more bytes.\n\n"
      "| mesh | bpv | connectivity + patches + control bpv | Hausdorff | RMS | coding | normal | tangential | seam RMS "
      "| inside RMS | seam vertices | seam share of worst 1% | spectral: connectivity + coefficients bpv | "
      "Hausdorff | RMS | normal | tangential |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string captions;
  for (const std::string& path : files) {
    const std::string name = fs::path(path).stem().string();
    Mesh mesh;
    if (!LoadWelded(path, &mesh)) return 1;
    const double diagonal = UsedScale(mesh).diagonal;  // the metrics' (Distortion::diagonal)
    const std::vector<double> normals = AreaWeightedUnitNormals(mesh);
    auto fail = [&](const Status& s) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), s.ToString().c_str());
      return 1;
    };
    // Floors.
    EncodeOptions base;
    base.mode = GeometryMode::kBspline;
    Encoded floor;
    {
      EncodeOptions o = base;
      o.control_bytes = 1u << 24;
      o.layers = 1;
      o.measure_geometric_map = true;
      const Status s = EncodeAndMeasure(mesh, o, &floor);
      if (!s.ok()) return fail(s);
    }
    const uint32_t patches = floor.enc.stats.bspline.patches;
    const int grid = int(floor.enc.stats.bspline.grid);
    auto cell = [](const Distortion& d) {
      return Fmt("%.3f", 100 * d.hausdorff) + " (" + Fmt("%.4f", 100 * d.rms) + ")";
    };
    const BsplineStats& fs = floor.enc.stats.bspline;
    auto fit = [&](double rms, double max) -> std::string {
      if (rms < 0 || max < 0) return "n/a";
      return Fmt("%.4f", 100 * rms / diagonal) + " / " + Fmt("%.3f", 100 * max / diagonal);
    };
    floors += "| " + name + " | " + std::to_string(mesh.num_vertices()) + " | " + std::to_string(patches) + " x " +
              std::to_string(grid) + "² | " + fit(fs.fit_rms_error, fs.fit_max_error) + " | " +
              fit(fs.geometric_fit_rms_error, fs.geometric_fit_max_error) + " | " + cell(floor.distortion) + " |";
    for (const auto& [p, g] : {std::pair<uint32_t, int>{patches, (grid * 3 + 1) / 2}, {patches, 2 * grid},
                               {4 * patches, grid}}) {
      EncodeOptions o = base;
      o.patches = p;
      o.grid = g;
      o.control_bytes = 1u << 24;
      o.layers = 1;
      Encoded e;
      const Status s = EncodeAndMeasure(mesh, o, &e);
      floors += " " + (s.ok() ? cell(e.distortion) : "(" + s.message() + ")") + " |";
    }
    floors += "\n";
    std::fflush(stdout);

    auto spectral = SpectralSweep(mesh);
    if (!spectral.ok()) return fail(spectral.status());
    std::vector<Distortion> spectral_d;
    for (const SpectralPoint& s : *spectral) {
      auto d = MeasureDistortion(mesh, s.decoded);
      if (!d.ok()) return fail(d.status());
      spectral_d.push_back(*d);
    }
    // The spectral point with the smallest Hausdorff error in `bytes`.
    auto best_spectral = [&](size_t bytes) -> int {
      int best = -1;
      for (size_t i = 0; i < spectral->size(); ++i) {
        if ((*spectral)[i].bytes > bytes) continue;
        if (best < 0 || spectral_d[i].hausdorff < spectral_d[size_t(best)].hausdorff) best = int(i);
      }
      return best;
    };

    const double floor_rms2 = floor.distortion.rms * floor.distortion.rms;
    for (double rate : rates) {
      EncodeOptions o = base;
      o.target_bpv = rate;
      Encoded e;
      const Status s = EncodeAndMeasure(mesh, o, &e);
      if (!s.ok()) {
        rows += "| " + name + " | " + Fmt("%g", rate) + " | (" + s.message() + ") |\n";
        continue;
      }
      const VertexErrors ve = MeasureVertexErrors(mesh, normals, e.decoded, &e.enc.vertex_map, diagonal);
      // Seams against inside, and the seams' share of the worst 1%.
      const std::vector<uint8_t>& wedges = e.enc.stats.bspline.vertex_wedges;
      double seam2 = 0, inside2 = 0;
      size_t seam_n = 0, inside_n = 0;
      std::vector<std::pair<double, bool>> worst;
      for (uint32_t i = 0; i < e.decoded.num_vertices() && i < wedges.size(); ++i) {
        if (wedges[i] == 0) continue;  // on no patch (a tg component or a loose vertex)
        const double x = ve.total[e.enc.vertex_map[i]];
        const bool seam = wedges[i] >= 2;
        (seam ? seam2 : inside2) += x * x;
        ++(seam ? seam_n : inside_n);
        worst.emplace_back(x, seam);
      }
      const size_t top = std::max<size_t>(1, worst.size() / 100);
      std::partial_sort(worst.begin(), worst.begin() + std::ptrdiff_t(std::min(top, worst.size())), worst.end(),
                        [](const auto& a, const auto& b) { return a.first > b.first; });
      size_t top_seam = 0;
      for (size_t i = 0; i < top && i < worst.size(); ++i) top_seam += worst[i].second;
      const double rms2 = e.distortion.rms * e.distortion.rms;
      const double bpv = 8.0 * double(e.enc.bytes.size()) / mesh.num_vertices();
      double section_bpv[3] = {0, 0, 0};  // connectivity (and header, topology), patches, control
      for (const SectionSize& sec : e.enc.stats.sections) {
        const int k = sec.name == "patches" ? 1 : sec.name == "control" ? 2 : 0;
        section_bpv[k] += 8.0 * double(sec.bytes) / mesh.num_vertices();
      }
      rows += "| " + name + " | " + Fmt("%.2f", bpv) + " | " + Fmt("%.2f", section_bpv[0]) + " + " +
              Fmt("%.2f", section_bpv[1]) + " + " + Fmt("%.2f", section_bpv[2]) + " | " +
              Fmt("%.3f", 100 * e.distortion.hausdorff) + " | " +
              Fmt("%.4f", 100 * e.distortion.rms) + " | " +
              Fmt("%.0f%%", rms2 > 0 ? 100 * std::max(0.0, rms2 - floor_rms2) / rms2 : 0) + " | " +
              Fmt("%.4f", 100 * ve.rms_normal) + " | " + Fmt("%.4f", 100 * ve.rms_tangential) + " | " +
              Fmt("%.4f", seam_n ? 100 * std::sqrt(seam2 / double(seam_n)) : 0) + " | " +
              Fmt("%.4f", inside_n ? 100 * std::sqrt(inside2 / double(inside_n)) : 0) + " | " +
              Fmt("%.1f%%", 100.0 * double(seam_n) / double(std::max<size_t>(1, seam_n + inside_n))) + " | " +
              Fmt("%.0f%%", 100.0 * double(top_seam) / double(top)) + " |";
      const int sp = best_spectral(e.enc.bytes.size());
      VertexErrors se;
      if (sp >= 0) {
        se = MeasureVertexErrors(mesh, normals, (*spectral)[size_t(sp)].decoded, nullptr, diagonal);
        const SpectralPoint& spt = (*spectral)[size_t(sp)];
        rows += " " + Fmt("%.2f", 8.0 * double(spt.connectivity_bytes) / mesh.num_vertices()) + " + " +
                Fmt("%.2f", 8.0 * double(spt.bytes - spt.connectivity_bytes) / mesh.num_vertices()) + " | " +
                Fmt("%.3f", 100 * spectral_d[size_t(sp)].hausdorff) + " | " +
                Fmt("%.4f", 100 * spectral_d[size_t(sp)].rms) + " | " + Fmt("%.4f", 100 * se.rms_normal) + " | " +
                Fmt("%.4f", 100 * se.rms_tangential) + " |\n";
      } else {
        rows += " | | | | |\n";
      }
      std::fflush(stdout);
      if (!out.empty() && sp >= 0 && std::abs(rate - figure_bpv) < 1e-9 &&
          std::find(figures.begin(), figures.end(), name) != figures.end()) {
        // Shaded and coloured by vertex error, ours then spectral's, one scale.
        std::vector<double> sorted;
        for (double x : ve.total) {
          if (x >= 0) sorted.push_back(x);
        }
        std::sort(sorted.begin(), sorted.end());
        const double scale = sorted.empty() ? 1 : std::max(1e-9, sorted[sorted.size() * 99 / 100]);
        const Camera cam = CameraFor(mesh);
        constexpr int kSize = 800;
        std::vector<Image> row;
        // Errors per decoded vertex, from per input vertex.
        auto per_decoded = [](const std::vector<double>& per_input, const std::vector<uint32_t>* map, uint32_t n) {
          std::vector<double> x(n);
          for (uint32_t i = 0; i < n; ++i) x[i] = per_input[map != nullptr ? (*map)[i] : i];
          return x;
        };
        const Mesh& sm = (*spectral)[size_t(sp)].decoded;
        const std::vector<float> ours_rgb =
            ErrorColors(per_decoded(ve.total, &e.enc.vertex_map, e.decoded.num_vertices()), scale);
        const std::vector<float> spectral_rgb = ErrorColors(per_decoded(se.total, nullptr, sm.num_vertices()), scale);
        const double sbpv = 8.0 * double((*spectral)[size_t(sp)].bytes) / mesh.num_vertices();
        const std::vector<std::string> labels[4] = {
            {"mode bspline, " + Fmt("%.2f", bpv) + " bpv", "Hausdorff " + Fmt("%.3f", 100 * e.distortion.hausdorff) + "%"},
            {"mode bspline: vertex error", "blue 0 to red " + Fmt("%.3f", 100 * scale) + "%"},
            {"spectral, " + Fmt("%.2f", sbpv) + " bpv", "Hausdorff " + Fmt("%.3f", 100 * spectral_d[size_t(sp)].hausdorff) + "%"},
            {"spectral: vertex error", "blue 0 to red " + Fmt("%.3f", 100 * scale) + "%"}};
        int k = 0;
        for (const auto& [m, rgb] : {std::pair<const Mesh*, const std::vector<float>*>{&e.decoded, nullptr},
                                     {&e.decoded, &ours_rgb},
                                     {&sm, nullptr},
                                     {&sm, &spectral_rgb}}) {
          auto img = RenderMesh(*m, cam, kSize, kSize, rgb);
          if (!img.ok()) return fail(img.status());
          const Status l = DrawLabel(&*img, labels[k++]);
          if (!l.ok()) return fail(l);
          row.push_back(std::move(*img));
        }
        const std::string file = "errors_" + name + "_" + Fmt("%g", figure_bpv) + "bpv.png";
        const Status w = WritePng((fs::path(out) / file).string(), SideBySide(row));
        if (!w.ok()) return fail(w);
        captions += "![" + file + "](" + file + ")\n\n" + name + " at " + Fmt("%.2f", bpv) +
                    " bpv, left to right: mode bspline (" + std::to_string(e.enc.stats.bspline.patches) + " x " +
                    std::to_string(e.enc.stats.bspline.grid) + "², Hausdorff " +
                    Fmt("%.3f", 100 * e.distortion.hausdorff) + "%), its vertex error, spectral coding at " +
                    Fmt("%.2f", 8.0 * double((*spectral)[size_t(sp)].bytes) / mesh.num_vertices()) +
                    " bpv (Hausdorff " + Fmt("%.3f", 100 * spectral_d[size_t(sp)].hausdorff) +
                    "%), its vertex error; blue 0 to red " + Fmt("%.3f", 100 * scale) +
                    "% of the diagonal (mode bspline's 99th percentile) and above.\n\n";
      }
    }
    std::fprintf(stderr, "%s done\n", name.c_str());
  }
  const std::string md = "# Where mode bspline's error comes from\n\nGenerated by `splinemesh_bench errors --meshes " + dir +
                         (out.empty() ? "" : " --out " + out) +
                         "` (issue 14, must-have 3). Errors are relative to the input's bounding-box diagonal; the "
                         "layout is the encoder's automatic one. The analysis is in the spec's implementation "
                         "notes (\"Where the error comes from\").\n\n" +
                         floors + "\n" + rows + "\n" + (captions.empty() ? "" : "### Renders\n\n" + captions);
  if (!out.empty()) std::ofstream(fs::path(out) / "README.md") << md;
  std::printf("%s", md.c_str());
  return 0;
}

}  // namespace splinemesh
