// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Choosing how one mesh is coded: the geometry mode (`--mode auto` picks,
// per primitive, whichever of bspline and tg gives the lower error at the
// requested rate) and the rate (`--bytes`, `--bpv`, `--max-error`), by
// encoding, decoding and measuring the surface distortion (metrics/).
//
// The rules, for a requested rate R (bytes, from --bytes or --bpv):
//   tg       the largest qp (1..16) whose stream fits in R;
//   bspline  control points sized so that the whole stream is R (within 3%);
//   auto     both, and the one with the lower symmetric Hausdorff error.
// For a maximum error E (symmetric Hausdorff relative to the diagonal):
//   tg       the smallest qp whose decoded mesh is within E;
//   bspline  the smallest stream whose decoded mesh is within E (a probe
//            encode with many layers, then a re-encode at the chosen size);
//   auto     both, and the smaller stream.
// bspline here includes refined streams (refinement layers after fewer
// control bytes), measured against the plain ones (see GeometryGoal).
// With neither, tg uses --qp; bspline its default rate; auto compares the
// two at the size of the tg stream. A goal a mode cannot reach is an error
// that says what it can reach.
#ifndef SPLINEMESH_CONVERTER_GEOMETRY_CHOICE_H_
#define SPLINEMESH_CONVERTER_GEOMETRY_CHOICE_H_

#include <string>
#include <vector>

#include "distortion.h"
#include "scale.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

// The tangential step, in normal steps, that the rate control tries for
// mode tg's local frames.
constexpr double kLocalTangentRatio = 1.5;

struct GeometryGoal {
  bool auto_mode = false;     // choose between tg and bspline (options.mode ignored)
  double max_error = 0;       // > 0: symmetric Hausdorff bound, relative to the diagonal
  bool measure = false;       // measure every layer even when no choice needs it
  // Auto mode: meshes with fewer vertices are coded in tg without trying
  // bspline (too few vertices for patches to pay for themselves).
  uint32_t auto_min_vertices = 200;
  // Mode tg at a rate or an error bound, when the options leave
  // tangent_ratio 0: also try local frames at kLocalTangentRatio (stream
  // 1.6) and keep what measures better (`splinemesh_bench local`: 5 points
  // more saving against Draco from 8 to 16 bits per vertex, fewer below).
  bool tg_local_frames = true;
  // Auto mode: only embedded (progressive) streams, that is mode bspline,
  // whose layers a loader can show one after another.
  bool progressive = false;
  // Mode bspline: where each control layer ends, by error: symmetric
  // Hausdorff bounds relative to the diagonal, decreasing (--layer-error).
  // The last layer is the smallest plain stream within the last bound (as
  // --max-error without refinement); each earlier layer ends where the
  // layout's measured curve of error against bytes crosses its bound. Not
  // with a rate, max_error or refinement.
  std::vector<double> layer_errors;
  // bspline with automatic patches and grid, at a rate or an error bound
  // the user gave (not at auto's default comparison at tg's size):
  // also try neighbouring layouts (patch count x 3/4 and x 3/2, grid - 4)
  // and the paper's 50 x 24^2, and keep the one with the lower error at the
  // rate (or the smaller stream within the bound). Up to five times the
  // bspline encoding work.
  bool search_layouts = true;
  // ... on meshes of at most this many vertices (each layout costs about
  // 1.5 s per 100k vertices on 2 cores; above, the automatic layout alone).
  uint32_t search_max_vertices = 250000;

  // Refinement layers (mode bspline). Explicit: refine_qp > 0 refines down to
  // the step of refine_qp-bit quantization on the largest side of the box,
  // refine_sparse > 0 adds a first sparse layer for the vertices farther than
  // that (relative to the diagonal); neither goes with a rate or an error
  // bound. Otherwise, at a rate or an error bound, the rate control also
  // tries refined streams (cells and sparse layers over fewer control bytes)
  // and keeps what measures best, unless no_refine.
  int refine_qp = 0;
  double refine_sparse = 0;
  bool no_refine = false;
  // Near-lossless: with max_error, every vertex must lie within max_error
  // (relative to the diagonal) of its input position, not only the surface
  // within it: tg at the qp whose cells are small enough, bspline with
  // refinement steps small enough.
  bool vertex_bound = false;
  // > 0: near-lossless, max_error = QuantizationError(mesh, N) with
  // vertex_bound (per mesh, since the error depends on its box).
  int near_lossless_qp = 0;
};

struct ChosenGeometry {
  EncodedMesh encoded;
  Mesh decoded;                           // the whole stream, decoded
  EncodeOptions options;                  // what it was encoded with (mode, qp, rate)
  // Against the input: one entry per layer (bspline, always when measuring
  // was asked for), or one entry for the whole stream; empty when nothing
  // needed it.
  std::vector<Distortion> distortion;
  std::string reason;                     // one line on why this mode and rate
  // Set when a rate was asked for and the stream stays more than 3% below
  // it because the mode cannot use more bytes (bspline at its approximation
  // floor, tg at qp 16): what happened and what would go further.
  std::string warning;
  double encode_ms = 0, decode_ms = 0;    // of the stream chosen (not of the search)
};

// Fails with kInvalidArgument when the goal cannot be met (the message says
// what the mode can do), and with the codec's errors otherwise.
Result<ChosenGeometry> ChooseAndEncode(const Mesh& mesh, const EncodeOptions& options, const GeometryGoal& goal);

// The target stream size a request gives, 0 for none.
uint64_t TargetBytes(const EncodeOptions& options, uint32_t num_vertices);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_GEOMETRY_CHOICE_H_
