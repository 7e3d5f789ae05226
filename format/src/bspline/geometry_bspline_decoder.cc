// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The bspline mode's decoder, stage by stage (the encoder is in
// geometry_bspline.cc; this file needs none of its dependencies, METIS
// among them, so that a decoder-only library is possible).
#include <cmath>
#include <string>

#include "bspline/box.h"
#include "bspline/control_image.h"
#include "bspline/control_section.h"
#include "bspline/geometry_bspline.h"
#include "bspline/j2k.h"
#include "bspline/patches_section.h"
#include "bspline/reconstruct.h"
#include "container/byte_io.h"
#include "refine/refine.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

Status DecodeGeometryBspline(ByteReader* pr, ByteReader* cr, ByteReader* rr, bool truncated_last,
                             const TgConnectivity& tg, const Layout& layout, const DecodeOptions& options,
                             std::vector<float>* positions, BsplineStats* stats) {
  const int layers = options.layers;
  const bool truncated = truncated_last && rr == nullptr;  // the control section was cut
  // 1. The patches section (bspline/patches_section.h).
  Patches P;
  std::vector<float> fixed;
  PatchesInfo info;
  SM_RETURN_IF_ERROR(ReadPatchesSection(pr, tg, layout, &P, &fixed, &info));

  // 2. The control section (bspline/control_section.h).
  ControlHeader h;
  SM_RETURN_IF_ERROR(h.Read(cr));
  std::vector<std::vector<int32_t>> corner_q;
  SM_RETURN_IF_ERROR(DecodeCorners(h.corners, P.num_patches, h.box.bits, &corner_q));
  const size_t num_layers = h.layer_end.size();
  if ((num_layers == 0) != (P.num_patches == 0)) return Corrupt("control: layer count does not fit the patches");
  int available = int(num_layers);
  if (num_layers == 0) {
    if (cr->remaining() != 0) return Corrupt("control: a codestream without patches");
  } else if (truncated) {
    while (available > 0 && h.layer_end[size_t(available) - 1] > cr->remaining()) --available;
    if (available == 0) return Truncated("control: the prefix holds no complete layer");
  } else if (h.layer_end.back() != cr->remaining()) {
    return Corrupt("control: codestream length differs from the layer table");
  }
  if (rr != nullptr && (P.num_patches == 0 || available != int(num_layers))) {
    return Corrupt("refine: refinement layers without every control layer");
  }
  const int use = layers <= 0 || layers > available ? available : layers;
  if (use == 0 && P.num_patches > 0) return Corrupt("control: no layer");
  // Refinement layers to decode: all with layers 0, else those beyond the
  // control layers.
  const int refine_layers = rr == nullptr ? 0 : layers <= 0 ? int(kMaxRefineLayers) : layers - int(num_layers);
  const uint8_t* codestream;
  SM_RETURN_IF_ERROR(cr->GetBytes(cr->remaining(), &codestream));
  if (stats != nullptr) {
    stats->patches = P.num_patches;
    stats->grid = P.grid;
    stats->cut_paths = info.cut_paths;
    stats->cut_edges = info.cut_edges;
    stats->tg_components = uint32_t(P.split.tg_components.size());
    stats->tg_vertices = info.tg_vertices;
    stats->layer_bytes = h.layer_end;
  }

  // 3. Parameterization, control image and evaluation (bspline/reconstruct.h).
  PatchMaps maps;
  if (P.num_patches == 0) {
    *positions = fixed;
  } else {
    const GridLayout g = MakeLayout(P.num_patches, P.grid);
    if (uint64_t(g.width()) * g.height() > (1u << 26)) return LimitExceeded("control: image too large");
    SM_RETURN_IF_ERROR(ParameterizePatches(P, FacesByPatch(P.face_patch, P.num_patches), &maps, false,
                                           options.second_solver_ordering ? SolverOrdering::kNatural
                                                                          : SolverOrdering::kAmd));
    const ImageShape shape{g.width(), g.height(), 3, kSampleBits};
    SM_ASSIGN_OR_RETURN(std::vector<int32_t> img, DecodeJ2k(codestream, h.layer_end[size_t(use) - 1], shape));
    SM_RETURN_IF_ERROR(
        Reconstruct(P, maps, img, DequantizeCorners(corner_q, h.box), h.ResidualBox(), fixed, positions));
  }
  // Control points far outside their box (only a damaged stream has them)
  // can take a surface past the binary32 range.
  for (float x : *positions) {
    if (!std::isfinite(x)) return Corrupt("control: a decoded position is not finite");
  }
  // 4. Refinement layers (refine/refine.h); DecodeRefinement checks the
  // positions it writes.
  if (refine_layers > 0) {
    const RefineGeometry rg = BuildRefineGeometry(P.split.full, *positions, EvaluatedVertices(maps, layout.num_welded),
                                                  GeometryCodingOrder(tg, layout));
    SM_RETURN_IF_ERROR(DecodeRefinement(rg, rr, truncated_last, refine_layers, positions));
  }
  return Status::Ok();
}

}  // namespace splinemesh
