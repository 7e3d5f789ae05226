// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The paper's comparison (its section 3, Figures 4 to 6) on the shared
// meshes: its setting (codec "paper" of compare: 50 patches of 24 x 24
// control points, degree 2, the JPEG 2000 layers alone) next to the
// codecs it was compared with, spectral coding (Karni and Gotsman 2000,
// our implementation), TG (mode tg on the grid: Touma and Gotsman's
// connectivity and parallelogram prediction) and, for MPEG-4's
// Topological Surgery, of which we have no implementation, Draco
// (edgebreaker connectivity and parallelogram prediction, its successor in
// practice); and the project's best (mode auto), at the same rates.
//
// Writes to --out (docs/paper by default):
//   README.md         the summary and per-mesh tables, and what they show
//   rd.png            the Hausdorff error against the rate, a panel per mesh
//   figure5_*.png     renders of two meshes at 2 and 4 bits per vertex
//   data/, rd.gp      the plotted points and the gnuplot script
#include "paper.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "compare.h"
#include "render.h"

namespace splinemesh {
namespace {

namespace fs = std::filesystem;

// Our codecs (the paper's setting, the project's best), then the ones the
// paper compared with; the order of the tables, plots and renders.
const char* const kOurs[] = {"paper", "splinemesh"};
const char* const kBaselines[] = {"spectral", "tg", "draco"};
const char* const kCodecs[] = {"paper", "splinemesh", "spectral", "tg", "draco"};
const char* const kLabels[] = {"B-spline, paper's setting", "splinemesh (auto)", "spectral (Karni-Gotsman)",
                               "TG (mode tg)", "Draco -cl 10 (for MPEG-4)"};

double ErrorOf(const ComparePoint& p, ErrorMetric metric) {
  return metric == ErrorMetric::kRms ? p.distortion.rms : p.distortion.hausdorff;
}

// The codec's error at `bpv`: the log-error interpolated linearly in bpv
// between the two points of its sweep around it; NaN outside its sweep.
double ErrorAtBpv(const std::vector<const ComparePoint*>& sweep, double bpv, ErrorMetric metric) {
  for (size_t i = 0; i + 1 < sweep.size(); ++i) {
    const double b0 = sweep[i]->bpv, b1 = sweep[i + 1]->bpv;
    if (b0 <= bpv && bpv <= b1 && b1 > b0) {
      const double t = (bpv - b0) / (b1 - b0);
      const double e0 = std::log(std::max(ErrorOf(*sweep[i], metric), 1e-12));
      const double e1 = std::log(std::max(ErrorOf(*sweep[i + 1], metric), 1e-12));
      return std::exp(e0 + t * (e1 - e0));
    }
  }
  for (const ComparePoint* p : sweep) {
    if (std::abs(p->bpv - bpv) < 1e-9) return ErrorOf(*p, metric);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The point of the codec's sweep nearest `bpv`, or null.
const ComparePoint* NearestPoint(const std::vector<const ComparePoint*>& sweep, double bpv) {
  const ComparePoint* best = nullptr;
  for (const ComparePoint* p : sweep) {
    if (best == nullptr || std::abs(p->bpv - bpv) < std::abs(best->bpv - bpv)) best = p;
  }
  return best;
}

struct Range {
  double lo, hi;
  const char* name;
};
// The paper's claim is about 4 to 10 bpv; below and above it, the rest.
// Half-open: [lo, hi).
const Range kRanges[] = {{0, 4, "below 4"}, {4, 10.001, "4-10"}, {10.001, 1e9, "above 10"}};
constexpr int kNumRanges = 3;

struct MeshRun {
  std::string name;
  uint32_t vertices = 0;
  CompareResult result;
};

// Mean saving of `ours` against `baseline` at equal error over every
// mesh's rates in the range, with the points ahead out of those counted;
// points whose error lies above the baseline's whole sweep (every point of
// it more accurate, though maybe larger) have no size to read off and are
// counted apart; "n/a" where the baseline's sweep does not reach our error.
std::string SavingCell(const std::vector<MeshRun>& runs, const std::string& ours, const std::string& baseline,
                       const Range& range, ErrorMetric metric) {
  double sum = 0;
  int n = 0, ahead = 0, missing = 0, beaten = 0;
  for (const MeshRun& m : runs) {
    const auto base = MeasuredSweep(m.result, baseline);
    for (const ComparePoint* p : MeasuredSweep(m.result, ours)) {
      const double rate = std::stod(p->parameter.substr(p->parameter.find('=') + 1));
      if (rate < range.lo || rate >= range.hi) continue;
      const double b = BytesAtError(base, ErrorOf(*p, metric), metric);
      if (b > 0) {
        const double s = 1.0 - double(p->bytes) / b;
        sum += s;
        ++n;
        if (s > 0) ++ahead;
      } else if (b == -2) {
        ++beaten;  // our error lies above the baseline's whole sweep
      } else {
        ++missing;  // the baseline's sweep does not reach our error
      }
    }
  }
  const std::string more = beaten > 0 ? "; " + std::to_string(beaten) + " above its sweep" : "";
  if (n == 0) return beaten > 0 ? std::to_string(beaten) + " above its sweep" : missing > 0 ? "n/a" : "-";
  return Fmt("%+.0f%%", 100 * sum / n) + " (" + std::to_string(ahead) + "/" + std::to_string(n) + more + ")";
}

Status WriteRenders(const Mesh& mesh, const MeshRun& run, double bpv, const std::string& path,
                    std::string* caption) {
  const Camera cam = CameraFor(mesh);
  constexpr int kSize = 600;
  std::vector<Image> row;
  SM_ASSIGN_OR_RETURN(Image original, RenderMesh(mesh, cam, kSize, kSize));
  SM_RETURN_IF_ERROR(DrawLabel(&original, {run.name + ", original", std::to_string(run.vertices) + " vertices"}));
  row.push_back(std::move(original));
  *caption = "original";
  for (int c = 0; c < 5; ++c) {
    const ComparePoint* p = NearestPoint(MeasuredSweep(run.result, kCodecs[c]), bpv);
    if (p == nullptr) continue;
    SM_ASSIGN_OR_RETURN(Image img, RenderMesh(p->decoded, cam, kSize, kSize));
    SM_RETURN_IF_ERROR(DrawLabel(&img, {kLabels[c], Fmt("%.2f", p->bpv) + " bpv",
                                        "Hausdorff " + Fmt("%.3f", 100 * p->distortion.hausdorff) + "%",
                                        "normal deviation " + Fmt("%.1f", p->distortion.normal_deviation) + "°"}));
    row.push_back(std::move(img));
    *caption += std::string(", ") + kLabels[c] + " at " + Fmt("%.2f", p->bpv) + " bpv (Hausdorff " +
                Fmt("%.3f", 100 * p->distortion.hausdorff) + "%, normal deviation " +
                Fmt("%.1f", p->distortion.normal_deviation) + "°)";
  }
  return WritePng(path, SideBySide(row));
}

}  // namespace

int RunPaper(int argc, char** argv) {
  std::string dir = "../shared/meshes", out = "docs/paper";
  std::vector<std::string> names;
  std::vector<std::string> figure_meshes = {"stanford-bunny", "homer"};
  CompareOptions options;
  options.rates = {2, 3, 4, 6, 8, 10, 12, 16};
  options.codecs.assign(std::begin(kCodecs), std::end(kCodecs));
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--names" && i + 1 < argc) names = SplitCommas(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--jobs" && i + 1 < argc) options.jobs = std::stoi(argv[++i]);
    else if (a == "--rates" && i + 1 < argc) options.rates = ParseDoubles(argv[++i]);
    else if (a == "--figures" && i + 1 < argc) figure_meshes = SplitCommas(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<std::string> files = MeshFiles(dir, names);
  if (files.empty()) return 1;
  std::error_code ec;
  fs::create_directories(fs::path(out) / "data", ec);
  if (ec) {
    std::fprintf(stderr, "%s: %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }
  std::vector<MeshRun> runs;
  std::vector<std::pair<std::string, std::string>> figures;  // file, caption
  for (const std::string& path : files) {
    MeshRun run;
    run.name = fs::path(path).stem().string();
    Mesh mesh;
    if (!LoadWelded(path, &mesh)) return 1;
    run.vertices = mesh.num_vertices();
    const auto t0 = std::chrono::steady_clock::now();
    auto r = RunCompare(mesh, options);
    if (!r.ok()) {
      std::fprintf(stderr, "%s: %s\n", run.name.c_str(), r.status().ToString().c_str());
      return 1;
    }
    run.result = std::move(*r);
    std::fprintf(stderr, "%s: %zu runs in %.1f s\n", run.name.c_str(), run.result.points.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (std::find(figure_meshes.begin(), figure_meshes.end(), run.name) != figure_meshes.end()) {
      for (double bpv : {2.0, 4.0}) {
        const std::string file = "figure5_" + run.name + "_" + Fmt("%g", bpv) + "bpv.png";
        std::string caption;
        const Status s = WriteRenders(mesh, run, bpv, (fs::path(out) / file).string(), &caption);
        if (!s.ok()) {
          std::fprintf(stderr, "%s: %s\n", file.c_str(), s.ToString().c_str());
          return 1;
        }
        figures.emplace_back(file, run.name + " near " + Fmt("%g", bpv) + " bpv, left to right: " + caption + ".");
      }
    }
    for (ComparePoint& p : run.result.points) p.decoded = Mesh();  // only the renders need them
    for (const char* c : kCodecs) {
      std::ofstream d(fs::path(out) / "data" / (run.name + "_" + c + ".dat"));
      d << "# bpv hausdorff% rms%\n";
      for (const ComparePoint* p : MeasuredSweep(run.result, c)) {
        d << p->bpv << " " << 100 * p->distortion.hausdorff << " " << 100 * p->distortion.rms << "\n";
      }
    }
    runs.push_back(std::move(run));
  }
  if (runs.empty()) {
    std::fprintf(stderr, "no meshes to run\n");
    return 1;
  }

  // The plots: one panel per mesh.
  const int cols = 4, rows = int((runs.size() + cols - 1) / cols);
  {
    std::ofstream gp(fs::path(out) / "rd.gp");
    gp << "set terminal pngcairo size 2400," << 560 * rows << " font ',11'\nset output 'rd.png'\n"
       << "set multiplot layout " << rows << "," << cols << "\nset logscale y\nset grid\n"
       << "set xlabel 'bits per vertex'\nset ylabel 'Hausdorff (% of diagonal)'\nset xrange [0:17]\n"
       << "set key top right font ',9'\n";
    for (const MeshRun& m : runs) {
      gp << "set title '" << m.name << " (" << m.vertices << " vertices)'\nplot ";
      for (int c = 0; c < 5; ++c) {
        gp << (c ? ", " : "") << "'data/" << m.name << "_" << kCodecs[c] << ".dat' using 1:2 with linespoints lw 2 pt "
           << c + 4 << " title \"" << kLabels[c] << "\"";
      }
      gp << "\n";
    }
    gp << "unset multiplot\n";
  }
  if (std::system(("cd '" + out + "' && gnuplot rd.gp > /dev/null 2>&1").c_str()) != 0) {
    std::fprintf(stderr, "gnuplot failed or is missing (apt-get install gnuplot-nox): rd.png not drawn\n");
  }

  std::ostringstream md;
  md << "# The paper's comparison on the shared meshes\n\n"
     << "Generated by `splinemesh_bench paper --meshes " << dir << " --out " << out
     << "` (issue 14, must-have 7); every number below comes from that run.\n\n"
     << "The paper (`../shared/seed/`, section 3) codes a dozen scanned meshes with 50 patches of 24 x 24 control "
        "points of degree 2 and compares the symmetric Hausdorff error (MESH, relative to the bounding-box "
        "diagonal) with spectral coding, Touma-Gotsman and MPEG-4 from 2 to 16 bits per vertex. It reports "
        "the best results below 8 bpv and an average gain of 30% over spectral coding from 4 to 10 bpv.\n\n"
     << "Here, on every mesh of `../shared/meshes` (welded, as every codec gets it):\n\n";
  for (int c = 0; c < 5; ++c) {
    static const char* const kWhat[] = {
        "mode bspline in the paper's setting: 50 patches of 24 x 24, degree 2, 4 JPEG 2000 layers, no "
        "refinement (`splinemesh compare --codecs paper`)",
        "the project's best: `splinemesh encode` in mode auto at the rate, the rate control's choice",
        "Karni and Gotsman's spectral coding (our implementation, patches of 500 vertices, a sweep of "
        "coefficient counts and bits; only the points no other beats in size and error)",
        "mode tg on the grid, qp 3 to 16: Touma-Gotsman connectivity and parallelogram prediction",
        "libdraco, edgebreaker and parallelogram prediction, -cl 10, qp 3 to 16; it stands in for MPEG-4's "
        "Topological Surgery, of which we have no implementation"};
    md << "- **" << kLabels[c] << "**: " << kWhat[c] << ".\n";
  }
  md << "\n## Summary\n\nMean bit saving at equal symmetric Hausdorff error (equal RMS below it), over every "
        "mesh's rates in the range; in parentheses, the (mesh, rate) pairs where the saving is positive, out of "
        "those where the baseline's sweep crosses our error; then the pairs where our error lies above the "
        "baseline's whole sweep (every point of it more accurate, though perhaps larger: no size to read off). "
        "Negative: the baseline needs fewer bits.\n\n";
  for (int metric = 0; metric < 2; ++metric) {
    const ErrorMetric em = metric == 0 ? ErrorMetric::kHausdorff : ErrorMetric::kRms;
    md << "**At equal " << (metric == 0 ? "Hausdorff" : "RMS") << " error**\n\n| codec | against |";
    for (const Range& r : kRanges) md << " " << r.name << " bpv |";
    md << "\n|---|---|";
    for (int k = 0; k < kNumRanges; ++k) md << "---|";
    md << "\n";
    for (const char* ours : kOurs) {
      std::vector<std::string> against(std::begin(kBaselines), std::end(kBaselines));
      if (std::string(ours) == "splinemesh") against.insert(against.begin(), "paper");
      for (const std::string& b : against) {
        md << "| " << ours << " | " << b << " |";
        for (const Range& r : kRanges) md << " " << SavingCell(runs, ours, b, r, em) << " |";
        md << "\n";
      }
    }
    md << "\n";
  }
  md << "![rate-distortion per mesh](rd.png)\n\n## Per mesh\n\nSymmetric Hausdorff error (% of the diagonal) "
        "at each rate, each codec's sweep interpolated in log-error; blank where its sweep does not reach the rate "
        "(the paper's setting cannot go below the bytes its connectivity and patches take).\n\n| mesh | bpv |";
  for (const char* l : kLabels) md << " " << l << " |";
  md << "\n|---|---|---|---|---|---|---|\n";
  for (const MeshRun& m : runs) {
    for (double rate : options.rates) {
      md << "| " << m.name << " | " << Fmt("%g", rate) << " |";
      for (const char* c : kCodecs) {
        const double e = ErrorAtBpv(MeasuredSweep(m.result, c), rate, ErrorMetric::kHausdorff);
        md << " " << (std::isfinite(e) ? Fmt("%.3f", 100 * e) : "") << " |";
      }
      md << "\n";
    }
  }
  if (!figures.empty()) {
    md << "\n## Renders (the paper's Figures 5 and 6)\n\nThe same camera for every codec, flat-shaded by face "
          "normal, each codec's point nearest the rate.\n\n";
    for (const auto& [file, caption] : figures) md << "![" << file << "](" << file << ")\n\n" << caption << "\n\n";
  }
  std::ofstream(fs::path(out) / "README.md") << md.str();
  std::printf("%s", md.str().c_str());
  return 0;
}

}  // namespace splinemesh
