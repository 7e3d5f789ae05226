// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// `splinemesh compare`: rate-distortion of splinemesh next to the baselines
// on one mesh, every codec run in-process on exactly the same input
// (positions welded, unused vertices dropped), every decoded result
// measured with metrics/ against that input.
//
// Codecs:
//   splinemesh    the product: `encode` (mode auto) at each --rates bpv
//   bspline       mode bspline at each --rates bpv
//   paper         mode bspline in the paper's setting (50 patches of 24 x 24,
//                 degree 2, JPEG 2000 layers, no refinement) at each --rates
//                 bpv; not run unless asked for, and a baseline in the savings
//   tg            mode tg, qp 3..16 (the MPEG-4 / Touma-Gotsman-style codec)
//   draco         libdraco, edgebreaker, -cl 10, qp 3..16
//   meshopt       meshoptimizer index + vertex codecs, position bits 4..16
//   meshopt+zstd  the same buffers through zstd -19
//   spectral      Karni and Gotsman 2000 (spectral.h): per-patch Laplacian
//                 eigenbasis, coefficients kept and quantized (a sweep)
#ifndef SPLINEMESH_CONVERTER_COMPARE_H_
#define SPLINEMESH_CONVERTER_COMPARE_H_

#include <functional>
#include <string>
#include <vector>

#include "attribute_compare.h"
#include "distortion.h"
#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

// The codecs compare runs by default.
std::vector<std::string> AllCompareCodecs();
// Those and the ones it runs only when asked for ("paper"), in the order
// its tables and plots list them.
std::vector<std::string> KnownCompareCodecs();

// The paper's layout (its section 3), the "paper" codec's.
constexpr uint32_t kPaperPatches = 50;
constexpr int kPaperGrid = 24;

struct CompareOptions {
  std::vector<double> rates = {2, 3, 4, 6, 8, 12, 16};  // bits per vertex, for splinemesh and bspline
  std::vector<std::string> codecs = AllCompareCodecs();
  int jobs = 2;  // runs at once
  // Called after each run with (done, total, what just finished).
  std::function<void(size_t, size_t, const std::string&)> progress;
};

struct ComparePoint {
  std::string codec;
  std::string parameter;  // "bpv=3", "qp=11", "bits=12"
  size_t bytes = 0;
  double bpv = 0;
  double connectivity_bpv = -1, geometry_bpv = -1;  // -1: the codec does not say
  Distortion distortion;
  double encode_ms = 0, decode_ms = 0;
  std::string note;  // splinemesh: the mode it chose
  Mesh decoded;
};

// For one of our rates: the bytes another codec needs for the same
// symmetric Hausdorff error (log-error interpolation along its sweep; -1
// when its sweep does not reach that error, -2 when it is better than
// that error everywhere), and our saving.
struct CompareSaving {
  double rate = 0;         // requested bpv
  size_t ours_bytes = 0;
  double ours_hausdorff = 0, ours_rms = 0;
  std::vector<std::string> codecs;
  std::vector<double> baseline_bytes;
  std::vector<double> saving;  // 1 - ours / baseline; NaN when baseline_bytes < 0
  // The same at equal RMS surface distance.
  std::vector<double> baseline_bytes_rms;
  std::vector<double> saving_rms;
  // ... and at equal normal deviation (the visual metric, Distortion).
  double ours_normal_deviation = 0;
  std::vector<double> baseline_bytes_visual;
  std::vector<double> saving_visual;
};

struct CompareResult {
  std::string input;
  uint32_t vertices = 0, faces = 0;
  std::vector<ComparePoint> points;  // grouped by codec, in sweep order
  std::vector<CompareSaving> savings;
  // With an input that has normals, texture coordinates or colours: each
  // codec with them (CompareAttributes), on the input's vertices as they
  // are, `attribute_vertices` of them.
  std::vector<AttributeRun> attributes;
  uint32_t attribute_vertices = 0;
};

// The bytes a codec's sweep needs for `hausdorff` (see CompareSaving).
// The measured points (bytes > 0) of one codec of a RunCompare result, in
// order of size.
std::vector<const ComparePoint*> MeasuredSweep(const CompareResult& result, const std::string& codec);

double BytesAtHausdorff(const std::vector<const ComparePoint*>& sweep, double hausdorff);
enum class ErrorMetric { kHausdorff, kRms, kNormalDeviation };
// ... for an error in one of the metrics.
double BytesAtError(const std::vector<const ComparePoint*>& sweep, double error, ErrorMetric metric);

Result<CompareResult> RunCompare(const Mesh& mesh, const CompareOptions& options);

// results.json, results.csv, rd.png / rd.svg (gnuplot), renders/*.png and
// index.html in `dir` (created). `gnuplot` missing is an error.
Status WriteCompareOutputs(const CompareResult& result, const Mesh& mesh, const std::string& dir,
                           std::vector<std::string>* notes);

// The stdout table: for each of our rates, the bytes each baseline needs
// for the same Hausdorff error and our saving.
std::string CompareTable(const CompareResult& result);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_COMPARE_H_
