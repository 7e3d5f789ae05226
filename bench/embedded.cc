// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Embedded quality (issue 14's target): a mode bspline stream at --bpv R
// (4, 6, 8 and 12 by default) lists its layers' prefixes; at every prefix
// from --from bits per vertex up (1 by default), the symmetric Hausdorff
// error of what a progressive loader shows there, next to that of the best
// single-rate stream the encoder makes of the prefix's size (`auto` at
// --bytes, tg and bspline with their rate control). --splits asks mode
// bspline for that many split layers after the cells layer of its refined
// candidates (--refine-splits). The target is a ratio
// of at most 1.25 at every prefix; the table gives each ratio, the summary
// how many prefixes meet it and the worst.
#include "embedded.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_util.h"
#include "geometry_choice.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

int RunEmbedded(int argc, char** argv) {
  std::string dir = "../shared/meshes";
  std::vector<std::string> names;
  std::vector<double> rates = {4, 6, 8, 12};
  double from = 1;
  int splits = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--meshes" && i + 1 < argc) dir = argv[++i];
    else if (a == "--names" && i + 1 < argc) names = SplitCommas(argv[++i]);
    else if (a == "--bpv" && i + 1 < argc) rates = ParseDoubles(argv[++i]);
    else if (a == "--from" && i + 1 < argc) from = std::atof(argv[++i]);
    else if (a == "--splits" && i + 1 < argc) splits = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<std::string> files = MeshFiles(dir, names);
  if (files.empty()) return 1;
  constexpr double kTarget = 1.25;
  std::printf("Mode bspline at --bpv R (--refine-splits %d): each listed prefix from %g bits/vertex against the best "
              "single-rate stream (auto) of its size, symmetric Hausdorff %% of the diagonal\n\n",
              splits, from);
  std::printf("| mesh | R | layer | prefix bpv | prefix Hausdorff | single-rate Hausdorff (mode) | ratio |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  struct Tally {
    int prefixes = 0, within = 0;
    double worst = 0, sum = 0;
  };
  std::vector<Tally> by_rate(rates.size());
  Tally all;
  for (const std::string& path : files) {
    Mesh mesh;
    if (!LoadWelded(path, &mesh)) return 1;
    const std::string name = std::filesystem::path(path).stem().string();
    const double nv = mesh.num_vertices();
    for (size_t r = 0; r < rates.size(); ++r) {
      EncodeOptions o;
      o.mode = GeometryMode::kBspline;
      o.target_bpv = rates[r];
      o.refine_splits = splits;
      GeometryGoal goal;
      goal.measure = true;
      auto stream = ChooseAndEncode(mesh, o, goal);
      if (!stream.ok()) {
        std::printf("| %s | %g | - | - | %s | | |\n", name.c_str(), rates[r], stream.status().message().c_str());
        continue;
      }
      const EncodedMesh& e = stream->encoded;
      for (size_t k = 0; k < e.layer_prefix.size() && k < stream->distortion.size(); ++k) {
        const double bpv = 8.0 * double(e.layer_prefix[k]) / nv;
        if (bpv < from) continue;
        EncodeOptions s;
        s.target_bytes = e.layer_prefix[k];
        GeometryGoal single;
        single.auto_mode = true;
        single.measure = true;
        auto best = ChooseAndEncode(mesh, s, single);
        const double h = stream->distortion[k].hausdorff;
        if (!best.ok() || best->distortion.empty()) {
          std::printf("| %s | %g | %zu | %.2f | %.4f | %s | |\n", name.c_str(), rates[r], k + 1, bpv, 100 * h,
                      best.ok() ? "not measured" : best.status().message().c_str());
          continue;
        }
        const double hb = best->distortion.back().hausdorff;
        const double ratio = hb > 0 ? h / hb : 1;
        const char* mode = best->options.mode == GeometryMode::kTg ? "tg" : "bspline";
        std::printf("| %s | %g | %zu | %.2f | %.4f | %.4f (%s, %.2f bpv) | %.2f%s |\n", name.c_str(), rates[r], k + 1,
                    bpv, 100 * h, 100 * hb, mode, 8.0 * double(best->encoded.bytes.size()) / nv, ratio,
                    ratio <= kTarget ? "" : " *");
        for (Tally* t : {&by_rate[r], &all}) {
          ++t->prefixes;
          t->within += ratio <= kTarget ? 1 : 0;
          t->worst = std::max(t->worst, ratio);
          t->sum += ratio;
        }
      }
      std::fflush(stdout);
    }
  }
  std::printf("\n| R | prefixes | within %.2fx | mean ratio | worst ratio |\n|---|---|---|---|---|\n", kTarget);
  for (size_t r = 0; r <= rates.size(); ++r) {
    const Tally& t = r < rates.size() ? by_rate[r] : all;
    const std::string label = r < rates.size() ? Fmt("%g", rates[r]) : "all";
    std::printf("| %s | %d | %d | %.2f | %.2f |\n", label.c_str(), t.prefixes, t.within,
                t.prefixes ? t.sum / t.prefixes : 0.0, t.worst);
  }
  return 0;
}

}  // namespace splinemesh
