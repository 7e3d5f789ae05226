// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The bspline mode's encoder, stage by stage; each stage is in its own file
// of bspline/ (see format/src/README.md), the decoder in
// geometry_bspline_decoder.cc.
#include "bspline/geometry_bspline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "bspline/box.h"
#include "bspline/control_image.h"
#include "bspline/control_section.h"
#include "bspline/j2k.h"
#include "bspline/patch_disc.h"
#include "bspline/parameterization.h"
#include "bspline/patches_section.h"
#include "bspline/reconstruct.h"
#include "bspline/segmentation.h"
#include "bspline/surface_fit.h"
#include "container/byte_io.h"
#include "container/stream_format.h"
#include "core/parallel.h"
#include "refine/refine.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

namespace {

// Automatic patch count and grid (EncodeOptions patches / grid 0).
constexpr uint32_t kAutoPatchesLarge = 50;
constexpr uint32_t kAutoVerticesPerPatch = 600;
constexpr int kAutoGridLarge = 24;
constexpr int kAutoGridSmall = 16;

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

Status CheckOptions(const EncodeOptions& options) {
  if (options.corner_bits < 1 || options.corner_bits > kSampleBits) return InvalidArgument("corner_bits must be 1 to 16");
  if (options.grid != 0 && (options.grid < options.degree + 1 || options.grid > int(kMaxGrid))) {
    return InvalidArgument("grid must be 0 (auto) or in degree + 1 .. " + std::to_string(kMaxGrid));
  }
  if (options.degree < 1 || options.degree > kMaxDegree) return InvalidArgument("degree must be in 1..5");
  if (options.stretch_steps < 0 || options.stretch_steps > kMaxStretchSteps) {
    return InvalidArgument("stretch_steps must be in 0..64");
  }
  if (options.layers < 1 || options.layers > int(kMaxLayers)) return InvalidArgument("layers must be in 1..16");
  return Status::Ok();
}

// Components with fewer welded vertices than `limit` would cost more as a
// surface than as vertices: mode tg codes them.
std::vector<uint32_t> SmallComponents(const ComponentSplit& cs, uint64_t limit) {
  std::vector<std::vector<uint32_t>> welded(cs.num_components);
  for (FaceId f = 0; f < cs.full.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) welded[cs.component[f]].push_back(cs.full.welded_at(3 * f + k));
  }
  std::vector<uint32_t> small;
  for (uint32_t c = 0; c < cs.num_components; ++c) {
    std::sort(welded[c].begin(), welded[c].end());
    const size_t count = size_t(std::unique(welded[c].begin(), welded[c].end()) - welded[c].begin());
    if (count < limit) small.push_back(c);
  }
  return small;
}

// Automatic patch count and grid (options 0): the paper's 50 patches of
// 24 x 24 from 30000 vertices up; below, one patch per 600 vertices with
// 16 x 16 control points, so that the control points stay well below the
// vertex count (measured on ../shared/meshes, see bench bspline).
void ChooseLayout(const Surface& surface, uint32_t num_welded, const EncodeOptions& options, uint32_t* patches,
                  int* grid) {
  uint32_t patch_vertices = 0;
  std::vector<uint8_t> seen(num_welded, 0);
  for (VertexId v : surface.corners) {
    const uint32_t w = surface.welded_of[TgVertex(v)].value();
    patch_vertices += seen[w] == 0;
    seen[w] = 1;
  }
  const uint32_t auto_patches = std::clamp<uint32_t>(
      uint32_t((patch_vertices + kAutoVerticesPerPatch / 2) / kAutoVerticesPerPatch), 1, kAutoPatchesLarge);
  *patches = options.patches > 0 ? options.patches : auto_patches;
  *grid = options.grid > 0 ? options.grid
                           : std::max(options.degree + 1, *patches >= kAutoPatchesLarge ? kAutoGridLarge : kAutoGridSmall);
}

}  // namespace

// Everything about the surfaces that does not depend on the rate.
struct BsplineAnalysis {
  Patches P;
  PatchMaps maps;                                  // every patch's parameterization
  std::vector<uint8_t> patches;                    // patches section payload
  ControlQuantization cq;                          // corners and residual grids
  std::vector<uint8_t> corner_coded;
  std::vector<int32_t> image;                      // residual image, kSampleBits samples
  std::vector<float> base_positions;               // welded; loose and tg vertices as decoded
  std::vector<float> fixed;                        // welded: what the patches section gives (loose, tg), else 0
  std::vector<uint32_t> coding_order;              // mode tg's vertex order (refinement layers)
  uint32_t num_welded = 0;
  BsplineStats stats;                              // without layers
};

Status AnalyzeBspline(const std::vector<float>& positions, const TgConnectivity& tg, const Layout& layout,
                      const EncodeOptions& options, std::shared_ptr<const BsplineAnalysis>* result) {
  SM_RETURN_IF_ERROR(CheckOptions(options));
  auto A = std::make_shared<BsplineAnalysis>();
  const auto t0 = Clock::now();
  Patches& P = A->P;
  // 1. Components too small for a patch go to mode tg. The grid that
  // decides which, before the automatic grid is known: the smallest
  // automatic one.
  P.split = SplitComponents(tg, layout);
  const int split_grid = options.grid > 0 ? options.grid : std::max(kAutoGridSmall, options.degree + 1);
  const uint64_t limit = options.tg_component_vertices >= 0 ? uint64_t(options.tg_component_vertices)
                                                            : uint64_t(split_grid) * uint64_t(split_grid);
  P.split.tg_components = SmallComponents(P.split, limit);
  ApplySplit(&P, layout.num_welded);
  P.loose = LooseVertices(P.split.full, layout.num_welded);

  // 2. Layout and segmentation (bspline/segmentation.h).
  uint32_t patches = 0;
  int grid = 0;
  ChooseLayout(P.surface, layout.num_welded, options, &patches, &grid);
  P.degree = options.degree;
  P.grid = uint32_t(grid);
  P.stretch_steps = options.stretch_steps;
  SegmentationOptions so;
  so.patches = patches;
  so.cap_cut_curvature = options.cap_cut_curvature;
  SM_ASSIGN_OR_RETURN(Segmentation seg, SegmentSurface(P.surface, positions, so));
  P.num_patches = seg.num_patches;
  P.face_patch = seg.face_patch;
  P.cut = seg.cut;
  const auto t1 = Clock::now();

  // 3. Parameterization (bspline/parameterization.h), as the decoder does it.
  const std::vector<std::vector<FaceId>> faces = FacesByPatch(P.face_patch, P.num_patches);
  if (Status s = ParameterizePatches(P, faces, &A->maps, options.resampled_fit); !s.ok()) {
    return Internal("bspline: " + s.message() + " after cutting");
  }
  // 4. Fit (bspline/surface_fit.h), patches in parallel.
  const BSplineBasis basis{int(P.grid), P.degree};
  std::vector<std::vector<double>> control(P.num_patches);
  std::vector<double> fit_ms(P.num_patches, 0.0), fit_max(P.num_patches, 0.0), fit_sum2(P.num_patches, 0.0);
  std::vector<double> geo_max(P.num_patches, 0.0), geo_sum2(P.num_patches, 0.0);
  // The geometric map's fit is the default fitter's: not measured beside the
  // resampled one.
  const bool measure_geometric = options.measure_geometric_map && !options.resampled_fit;
  const std::vector<uint32_t> local_faces =
      measure_geometric ? LocalFaceIndex(faces, P.face_patch.size()) : std::vector<uint32_t>();
  SM_RETURN_IF_ERROR(ParallelFor(P.num_patches, 0, [&](uint32_t p) -> Status {
    const std::vector<double>& uv = A->maps.uv[p];
    const IndexMap<Wedge, WeldedVertex>& welded = A->maps.wedge_welded[p];
    std::vector<double> xyz(welded.size() * 3);
    for (Wedge w(0); w < Wedge(uint32_t(welded.size())); ++w) {
      for (int k = 0; k < 3; ++k) xyz[3 * size_t(w.value()) + k] = positions[3 * size_t(welded[w].value()) + k];
    }
    const auto b = Clock::now();
    const double smoothing = options.smoothing * double(welded.size()) / double(P.grid * P.grid);
    if (options.resampled_fit) {
      const int m = std::max(2 * int(P.grid), int(std::ceil(1.5 * std::sqrt(double(welded.size())))));
      SM_RETURN_IF_ERROR(FitSurfaceResampled(basis, uv, xyz, A->maps.triangles[p], m, &control[p]));
    } else {
      SM_RETURN_IF_ERROR(FitSurface(basis, uv, xyz, smoothing, &control[p]));
    }
    fit_ms[p] = Ms(b, Clock::now());
    // The fit's own error (control points unquantized) at the vertices:
    // the largest distance and the sum of squares.
    auto fit_error = [&](const std::vector<double>& c, const std::vector<double>& at_uv, double* max, double* sum2) {
      double worst2 = 0;
      *sum2 = 0;
      for (size_t w = 0; w < welded.size(); ++w) {
        double at[3];
        EvaluateSurface(basis, c.data(), at_uv[2 * w], at_uv[2 * w + 1], at);
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (at[k] - xyz[3 * w + k]) * (at[k] - xyz[3 * w + k]);
        worst2 = std::max(worst2, d2);
        *sum2 += d2;
      }
      *max = std::sqrt(worst2);
    };
    fit_error(control[p], uv, &fit_max[p], &fit_sum2[p]);
    if (measure_geometric) {
      // The same fit on the map whose stretch steps see the input's faces.
      const PatchDisc d = BuildPatchDisc(P.surface, P.face_patch, p, faces[p], P.cut, &local_faces);
      std::vector<double> guv, gcontrol;
      SM_RETURN_IF_ERROR(Parameterize(d, P.stretch_steps, &guv, SolverOrdering::kAmd, &xyz));
      SM_RETURN_IF_ERROR(FitSurface(basis, guv, xyz, smoothing, &gcontrol));
      fit_error(gcontrol, guv, &geo_max[p], &geo_sum2[p]);
    }
    return Status::Ok();
  }));
  A->maps.triangles.clear();
  BsplineStats& st = A->stats;
  st.patches = P.num_patches;
  st.grid = P.grid;
  double sum2 = 0, gsum2 = 0;
  size_t wedges = 0;
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    st.parameterize_ms += A->maps.ms[p];  // summed over patches (CPU time, not wall time)
    st.fit_ms += fit_ms[p];
    st.patch_faces.push_back(uint32_t(faces[p].size()));
    st.patch_boundary.push_back(A->maps.boundary[p]);
    st.patch_fit_max_error.push_back(fit_max[p]);
    sum2 += fit_sum2[p];
    gsum2 += geo_sum2[p];
    wedges += A->maps.wedge_welded[p].size();
    st.fit_max_error = std::max(st.fit_max_error, fit_max[p]);
    if (measure_geometric) st.geometric_fit_max_error = std::max(st.geometric_fit_max_error, geo_max[p]);
  }
  st.fit_rms_error = wedges ? std::sqrt(sum2 / double(wedges)) : 0;
  if (measure_geometric && wedges > 0) st.geometric_fit_rms_error = std::sqrt(gsum2 / double(wedges));
  st.vertex_wedges.assign(layout.num_welded, 0);  // in welded order here, in decoded order in EncodedMesh::stats
  for (const auto& ww : A->maps.wedge_welded) {
    for (WeldedVertex w : ww) {
      uint8_t& n = st.vertex_wedges[w.value()];
      if (n < 255) ++n;
    }
  }
  for (const auto& paths : seg.cut_paths) {
    st.cut_paths += uint32_t(paths.size());
    for (const auto& path : paths) st.cut_edges += uint32_t(path.size() - 1);
  }
  const auto t2 = Clock::now();

  // 5. The patches section (bspline/patches_section.h), with the tg
  // components' geometry.
  std::vector<float> tg_positions;
  std::vector<uint8_t> tg_payload;
  if (!P.split.tg_components.empty()) {
    ByteWriter tw;
    SM_RETURN_IF_ERROR(
        EncodeGeometryTg(positions, options.position_bits, tg, layout, &tw, &tg_positions, &P.split.tg_vertex));
    tg_payload = tw.Take();
    for (uint32_t w = 0; w < layout.num_welded; ++w) st.tg_vertices += P.split.tg_vertex[w];
  }
  st.tg_components = uint32_t(P.split.tg_components.size());
  ByteWriter pw;
  SM_RETURN_IF_ERROR(WritePatchesSection(P, seg.cut_paths, positions, tg_payload, &pw));
  A->patches = pw.Take();

  // 6. The control points as corners and a residual image
  // (bspline/control_section.h, bspline/control_image.h).
  A->cq = QuantizeControl(control, P.grid, options.corner_bits);
  A->corner_coded = EncodeCorners(A->cq.corner_q, options.corner_bits);
  A->image = ToImage(MakeLayout(P.num_patches, P.grid), A->cq.grids);

  // What the decoder has before any surface: the loose vertices as their
  // 16 bits give them and the tg components' as the tg coder gives them.
  // The base positions are the input's elsewhere (what refinement aims at).
  A->fixed.assign(size_t(layout.num_welded) * 3, 0.0f);
  A->base_positions = positions;
  auto fix = [&](uint32_t w, const float* p) {
    for (int k = 0; k < 3; ++k) A->fixed[3 * size_t(w) + k] = A->base_positions[3 * size_t(w) + k] = p[k];
  };
  for (uint32_t w = 0; w < layout.num_welded; ++w) {
    if (!P.split.tg_vertex.empty() && P.split.tg_vertex[w]) fix(w, &tg_positions[3 * size_t(w)]);
  }
  const std::vector<float> loose = LooseAsDecoded(P, positions);
  for (size_t i = 0; i < P.loose.size(); ++i) fix(P.loose[i], &loose[3 * i]);
  A->num_welded = layout.num_welded;
  A->coding_order = GeometryCodingOrder(tg, layout);
  st.segment_ms = Ms(t0, t1);
  st.patches_wall_ms = Ms(t1, t2);
  st.image_ms = Ms(t2, Clock::now());
  *result = std::move(A);
  return Status::Ok();
}

std::vector<size_t> NonRisingLayers(const std::vector<LayerError>& error) {
  std::vector<size_t> keep;
  if (error.empty()) return keep;
  // From the last layer back: keep a layer if it is worse than the next
  // layer kept (its largest error above, or the same and its RMS above).
  keep.push_back(error.size() - 1);
  for (size_t k = error.size() - 1; k-- > 0;) {
    const LayerError& a = error[k];
    const LayerError& b = error[keep.back()];
    if (a.max > b.max || (a.max == b.max && a.rms > b.rms)) keep.push_back(k);
  }
  std::reverse(keep.begin(), keep.end());
  return keep;
}

namespace {

// The largest and the RMS distance between two sets of welded positions.
LayerError WeldedError(const std::vector<float>& a, const std::vector<float>& b) {
  double worst2 = 0, sum2 = 0;
  const size_t n = std::min(a.size(), b.size()) / 3;
  for (size_t v = 0; v < n; ++v) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = double(a[3 * v + k]) - b[3 * v + k];
      d2 += d * d;
    }
    worst2 = std::max(worst2, d2);
    sum2 += d2;
  }
  return {std::sqrt(worst2), n > 0 ? std::sqrt(sum2 / double(n)) : 0.0};
}

}  // namespace

Status EncodeBsplineControl(const BsplineAnalysis& A, const EncodeOptions& options, size_t fixed_bytes,
                            uint32_t num_vertices, BsplineEncoding* out) {
  if (options.layers < 1 || options.layers > int(kMaxLayers)) return InvalidArgument("layers must be in 1..16");
  const Patches& P = A.P;
  const GridLayout g = MakeLayout(P.num_patches, P.grid);
  out->patches = A.patches;
  out->stats = A.stats;
  BsplineStats& st = out->stats;
  std::vector<uint32_t> targets = options.layer_bytes;
  uint64_t control_bytes = options.control_bytes;
  const uint64_t total = options.target_bytes > 0 ? options.target_bytes
                         : options.target_bpv > 0 ? uint64_t(std::llround(options.target_bpv * num_vertices / 8.0))
                                                  : 0;
  const bool refine = options.refine_step > 0 || options.refine_sparse > 0;
  if (total > 0 && refine) {
    return InvalidArgument("with refinement layers give control_bytes or layer_bytes, not a stream target");
  }
  // Everything but the codestream: the stream so far, the patches section,
  // the control header and both sections' framing.
  auto fixed_for = [&](size_t layers) -> uint64_t {
    return fixed_bytes + out->patches.size() + ControlHeader::MaxBytes(A.corner_coded.size(), layers) +
           2 * kMaxSectionFramingBytes;
  };
  if (!options.layer_bpv.empty()) {
    if (!targets.empty() || control_bytes > 0 || total > 0) {
      return InvalidArgument("layer_bpv sets every layer's size: give no layer_bytes, control_bytes or stream target "
                             "with it");
    }
    if (options.layer_bpv.size() > kMaxLayers) return InvalidArgument("at most 16 layers");
    const uint64_t fixed = fixed_for(options.layer_bpv.size());
    for (size_t k = 0; k < options.layer_bpv.size(); ++k) {
      const double bpv = options.layer_bpv[k];
      if (!(bpv > 0) || bpv > 1e6) return InvalidArgument("layer_bpv: each rate must be positive bits per vertex");
      const uint64_t bytes = uint64_t(std::llround(bpv * num_vertices / 8.0));
      char what[160];
      std::snprintf(what, sizeof what, "layer %zu at %g bits/vertex (%llu bytes)", k + 1, bpv,
                    (unsigned long long)bytes);
      if (bytes < fixed + 64) {
        return InvalidArgument(std::string(what) + " is too small for mode bspline here: connectivity and patches " +
                               "alone take " + std::to_string(fixed) + " bytes; ask for at least " +
                               std::to_string(fixed + 64));
      }
      const uint32_t t = uint32_t(std::min<uint64_t>(bytes - fixed, 1u << 30));
      if (!targets.empty() && t <= targets.back()) {
        return InvalidArgument(std::string(what) + " does not come after the layer before it: layer_bpv must increase");
      }
      targets.push_back(t);
    }
  }
  if (total > 0) {
    const uint64_t fixed = fixed_for(size_t(options.layers));
    if (total < fixed + 64) {
      return InvalidArgument("a " + std::to_string(total) + "-byte stream is too small for mode bspline here: " +
                             "connectivity and patches alone take " + std::to_string(fixed) +
                             " bytes; ask for at least " + std::to_string(fixed + 64));
    }
    control_bytes = total - fixed;
  }
  if (targets.empty()) {
    // Default: the last layer at `control_bytes` (or 4 bits per vertex),
    // each earlier layer half the next.
    const uint32_t last = control_bytes > 0 ? uint32_t(std::min<uint64_t>(control_bytes, 1u << 30))
                                            : std::max<uint32_t>(256, A.num_welded / 2);
    targets.resize(size_t(options.layers));
    for (int k = options.layers - 1; k >= 0; --k) {
      targets[size_t(k)] = std::max<uint32_t>(64, last >> (options.layers - 1 - k));
    }
  }
  if (targets.size() > kMaxLayers) return InvalidArgument("at most 16 layers");
  const ImageShape shape{g.width(), g.height(), 3, kSampleBits};
  J2kStream j2k;  // empty when there is no patch
  // What the decoder reconstructs at every layer count (bspline/reconstruct.h).
  auto code = [&]() -> Status {
    j2k = J2kStream{};
    out->decoded.clear();
    if (P.num_patches == 0) return Status::Ok();
    const auto t_code = Clock::now();
    SM_ASSIGN_OR_RETURN(j2k, EncodeJ2k(A.image, shape, targets, 5));
    const auto t_decode = Clock::now();
    st.image_ms += Ms(t_code, t_decode);
    for (size_t k = 0; k < j2k.layer_end.size(); ++k) {
      SM_ASSIGN_OR_RETURN(std::vector<int32_t> img, DecodeJ2k(j2k.bytes.data(), j2k.layer_end[k], shape, j2k.header));
      std::vector<float> pos;
      SM_RETURN_IF_ERROR(Reconstruct(P, A.maps, img, A.cq.corner_d, A.cq.rbox, A.fixed, &pos));
      out->decoded.push_back(std::move(pos));
    }
    st.verify_ms += Ms(t_decode, Clock::now());
    return Status::Ok();
  };
  SM_RETURN_IF_ERROR(code());
  st.merged_layers = 0;
  if (options.monotone_layers && options.layer_bytes.empty() && options.layer_bpv.empty()) {
    // The error never rises from one layer to the next: a layer whose
    // largest vertex error is below a later layer's (or the same, with no
    // larger RMS error: a layer that shows nothing new) is merged into the
    // next one (its bytes go to it), and the rest coded again; the last
    // layer keeps its size. Each pass drops at least one layer.
    for (;;) {
      std::vector<LayerError> error(out->decoded.size());
      for (size_t k = 0; k < error.size(); ++k) error[k] = WeldedError(out->decoded[k], A.base_positions);
      const std::vector<size_t> keep = NonRisingLayers(error);
      if (keep.size() == error.size()) break;
      // Layer k of the codestream ends target j2k.layer_target[k] (JPEG 2000
      // may have merged a target it could not match; the last layer ends
      // the last target, so the size stays).
      std::vector<uint32_t> kept;
      for (size_t k : keep) kept.push_back(targets[j2k.layer_target[k]]);
      st.merged_layers += uint32_t(error.size() - kept.size());
      targets = std::move(kept);
      SM_RETURN_IF_ERROR(code());
    }
  }
  ControlHeader h;
  h.box = A.cq.box;
  h.residual_range = A.cq.rbox.range;
  h.corners = A.corner_coded;
  h.layer_end = j2k.layer_end;
  h.compact = j2k.compact;
  h.bare = j2k.bare;
  h.coded_layers = uint8_t(j2k.coded_layers);
  h.levels = uint8_t(j2k.levels);
  ByteWriter cw;
  h.Write(&cw);
  out->codestream_offset = cw.size();
  cw.PutBytes(j2k.bytes);
  out->control = cw.Take();
  out->layer_end = j2k.layer_end;
  st.layer_bytes = j2k.layer_end;
  out->control_layers = out->decoded.size();
  return EncodeBsplineRefine(A, options, out);
}

Status EncodeBsplineRefine(const BsplineAnalysis& A, const EncodeOptions& options, BsplineEncoding* out) {
  out->decoded.resize(out->control_layers);
  out->refine.clear();
  out->refine_end.clear();
  out->refine_minor = 3;
  BsplineStats& st = out->stats;
  st.refine_layers = 0;
  const Patches& P = A.P;
  if ((options.refine_step > 0 || options.refine_sparse > 0) && P.num_patches > 0) {
    const RefineGeometry rg = BuildRefineGeometry(P.split.full, out->decoded.back(),
                                                  EvaluatedVertices(A.maps, A.num_welded), A.coding_order);
    RefinePlan plan;
    plan.step = options.refine_step;
    plan.splits = options.refine_splits;
    plan.sparse_threshold = options.refine_sparse;
    RefineEncoding re;
    SM_RETURN_IF_ERROR(EncodeRefinement(rg, A.base_positions, out->decoded.back(), plan, &re));
    out->refine = std::move(re.section);
    out->refine_end = std::move(re.layer_end);
    out->refine_minor = re.minor;
    for (auto& d : re.decoded) out->decoded.push_back(std::move(d));
    st.refine_layers = uint32_t(out->refine_end.size());
  }
  return Status::Ok();
}

Status EncodeGeometryBspline(const std::vector<float>& positions, const TgConnectivity& tg, const Layout& layout,
                             const EncodeOptions& options, size_t fixed_bytes, uint32_t num_vertices,
                             BsplineEncoding* out) {
  std::shared_ptr<const BsplineAnalysis> analysis;
  SM_RETURN_IF_ERROR(AnalyzeBspline(positions, tg, layout, options, &analysis));
  return EncodeBsplineControl(*analysis, options, fixed_bytes, num_vertices, out);
}

}  // namespace splinemesh
