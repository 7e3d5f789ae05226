// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Geometry mode `bspline`, after "A multiple B-Spline representation for
// progressive 3D mesh compression" (../shared/seed/): the surface is cut into
// disc patches (bspline/segmentation.h), each parameterized from
// connectivity alone (bspline/parameterization.h) and approximated by a
// B-spline surface (bspline/surface_fit.h) whose control points are coded as
// a JPEG 2000 image with quality layers (bspline/control_image.h,
// bspline/j2k.h). The decoder recomputes the parameterization and samples
// each surface at its vertices (bspline/reconstruct.h); a vertex in several
// patches (a border) or on a cut gets the mean of its evaluations, so there
// are no cracks. Optional refinement layers follow (refine/refine.h).
//
// Sections: `patches` (bspline/patches_section.h), `control`
// (bspline/control_section.h) and optionally `refine`. This file only runs
// the stages in order.
#ifndef SPLINEMESH_BSPLINE_GEOMETRY_BSPLINE_H_
#define SPLINEMESH_BSPLINE_GEOMETRY_BSPLINE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "bspline/reconstruct.h"
#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

class ByteReader;
class StageClock;

struct BsplineEncoding {
  std::vector<uint8_t> patches;  // section payloads
  std::vector<uint8_t> control;
  std::vector<uint32_t> layer_end;            // codestream bytes up to each layer
  size_t codestream_offset = 0;               // of the codestream within `control`
  size_t control_layers = 0;                  // entries of `decoded` from control layers
  std::vector<uint8_t> refine;                // refine section payload; empty: none
  std::vector<size_t> refine_end;             // refine payload bytes up to each refinement layer
  int refine_minor = 3;                       // the stream minor version the refine section needs
  std::vector<std::vector<float>> decoded;    // welded positions for 1..K layers, then each refinement layer
  BsplineStats stats;
};

// The rate-independent part of the encoder: segmentation, parameterization,
// fits, the patches section and the residual image. Encoding the control
// section at several rates from one analysis repeats none of it.
struct BsplineAnalysis;
Status AnalyzeBspline(const std::vector<float>& positions, const TgConnectivity& tg, const Layout& layout,
                      const EncodeOptions& options, std::shared_ptr<const BsplineAnalysis>* analysis);
// Uses the rate fields of `options`: layers, layer_bytes, control_bytes,
// target_bytes, target_bpv, refine_*.
Status EncodeBsplineControl(const BsplineAnalysis& analysis, const EncodeOptions& options, size_t fixed_bytes,
                            uint32_t num_vertices, BsplineEncoding* out);

// The layers to keep so that the error never rises from one layer to the
// next: indices into `error` (each layer's vertex errors), always with the
// last; a layer is dropped when its largest error is below that of a later
// layer kept, or the same with an RMS error no larger (it shows nothing
// new); its bytes then go to the next layer.
struct LayerError {
  double max = 0, rms = 0;
};
std::vector<size_t> NonRisingLayers(const std::vector<LayerError>& error);

// Replaces the refinement of `out` (an EncodeBsplineControl result) with
// the one options.refine_* ask for (none when they are 0).
Status EncodeBsplineRefine(const BsplineAnalysis& analysis, const EncodeOptions& options, BsplineEncoding* out);

// Both steps. `positions`: welded positions (3 floats each) in welded order.
// `fixed_bytes`: the stream bytes before the patches section, for targets
// on the whole stream (options.target_bytes / target_bpv).
Status EncodeGeometryBspline(const std::vector<float>& positions, const TgConnectivity& tg, const Layout& layout,
                             const EncodeOptions& options, size_t fixed_bytes, uint32_t num_vertices,
                             BsplineEncoding* out);

// Decodes with the first options.layers layers, control then refinement (0: all).
// `minor`: the stream's minor version (how to read `refine`).
// `truncated`: the last section present (control, or refine when there is
// one; `refine` may be null) was cut short; decode the complete layers it
// holds. Safe on untrusted input.
// With `stats`, also fills what the sections say (patches, grid, cut paths,
// tg components, layer ends) for reports. With `frames`, also what the
// attribute predictions read (bspline/reconstruct.h): the patches' maps and,
// with frames->with_normals, the first control layer's surface normals.
// With `clock`, times its stages.
// With `prepared`, the patches section and the parameterization are taken
// from it where it has them (`read`, `parameterized`), and put in it where
// it has not (DecodeCache keeps it; the caller makes sure that it comes from
// the same bytes and options).
struct BsplinePrepared {
  bool read = false;           // P, fixed, info: the patches section
  bool parameterized = false;  // maps
  Patches P;
  std::vector<float> fixed;
  PatchesInfo info;
  PatchMaps maps;
};
Status DecodeGeometryBspline(ByteReader* patches, ByteReader* control, ByteReader* refine, int minor, bool truncated,
                             const TgConnectivity& tg, const Layout& layout, const DecodeOptions& options,
                             std::vector<float>* positions, BsplineStats* stats = nullptr,
                             SurfaceFrames* frames = nullptr, StageClock* clock = nullptr,
                             BsplinePrepared* prepared = nullptr);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_GEOMETRY_BSPLINE_H_
