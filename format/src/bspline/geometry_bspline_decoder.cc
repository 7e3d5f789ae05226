// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The bspline mode's decoder, stage by stage (the encoder is in
// geometry_bspline.cc; this file needs none of its dependencies, METIS
// among them, so that a decoder-only library is possible).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "bspline/box.h"
#include "bspline/control_image.h"
#include "bspline/control_section.h"
#include "bspline/geometry_bspline.h"
#include "bspline/j2k.h"
#include "bspline/patches_section.h"
#include "bspline/reconstruct.h"
#include "container/byte_io.h"
#include "core/stage_clock.h"
#include "refine/refine.h"
#include "tg/geometry_tg.h"

namespace splinemesh {
namespace {

// DecodeOptions::base_perturbation: each coordinate moves by up to
// `fraction` of the diagonal, from a fixed hash of its index (splitmix64).
void PerturbBase(double fraction, std::vector<float>* positions) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t i = 0; i < positions->size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], double((*positions)[i]));
    hi[i % 3] = std::max(hi[i % 3], double((*positions)[i]));
  }
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += hi[k] > lo[k] ? (hi[k] - lo[k]) * (hi[k] - lo[k]) : 0.0;
  const double amount = fraction * std::sqrt(d2);
  for (size_t i = 0; i < positions->size(); ++i) {
    uint64_t z = (uint64_t(i) + 1) * 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    const double r = double(z >> 11) / double(1ull << 53) * 2 - 1;  // [-1, 1)
    (*positions)[i] = float(double((*positions)[i]) + r * amount);
  }
}

}  // namespace

Status DecodeGeometryBspline(ByteReader* pr, ByteReader* cr, ByteReader* rr, int minor, bool truncated_last,
                             const TgConnectivity& tg, const Layout& layout, const DecodeOptions& options,
                             std::vector<float>* positions, BsplineStats* stats, SurfaceFrames* frames,
                             StageClock* clock, BsplinePrepared* prepared) {
  StageClock none(nullptr);
  if (clock == nullptr) clock = &none;
  BsplinePrepared local;
  if (prepared == nullptr) prepared = &local;
  const int layers = options.layers;
  const bool truncated = truncated_last && rr == nullptr;  // the control section was cut
  // 1. The patches section (bspline/patches_section.h).
  if (!prepared->read) {
    SM_RETURN_IF_ERROR(ReadPatchesSection(pr, minor, tg, layout, &prepared->P, &prepared->fixed, &prepared->info));
    prepared->read = true;
  }
  const Patches& P = prepared->P;
  const std::vector<float>& fixed = prepared->fixed;
  const PatchesInfo& info = prepared->info;

  // 2. The control section (bspline/control_section.h).
  ControlHeader h;
  SM_RETURN_IF_ERROR(h.Read(cr, minor));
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

  clock->Lap(&DecodeTimings::patches);
  // 3. Parameterization, control image and evaluation (bspline/reconstruct.h).
  PatchMaps& maps = prepared->maps;
  if (P.num_patches == 0) {
    *positions = fixed;
    if (frames != nullptr) {
      frames->corner_uv.assign(size_t(P.split.full.num_faces()) * 6, std::nan(""));
      frames->normals.assign(frames->with_normals ? size_t(layout.num_welded) * 3 : 0, 0.0);
    }
  } else {
    const GridLayout g = MakeLayout(P.num_patches, P.grid);
    if (uint64_t(g.width()) * g.height() > (1u << 26)) return LimitExceeded("control: image too large");
    if (!prepared->parameterized) {
      SM_RETURN_IF_ERROR(ParameterizePatches(P, FacesByPatch(P.face_patch, P.num_patches), &maps, frames != nullptr,
                                             options.second_solver_ordering ? SolverOrdering::kNatural
                                                                            : SolverOrdering::kAmd));
      prepared->parameterized = true;
    }
    clock->Lap(&DecodeTimings::parameterize);
    const ImageShape shape{g.width(), g.height(), 3, kSampleBits};
    // A compact codestream (1.8) starts after COD, a bare one (1.9) with
    // its first packet: what they leave out follows from the image's shape
    // and the two bytes of the header.
    const std::vector<uint8_t> header = h.bare      ? J2kBareHeader(shape, h.coded_layers, h.levels)
                                        : h.compact ? J2kMainHeader(shape, h.coded_layers, h.levels)
                                                    : std::vector<uint8_t>();
    SM_ASSIGN_OR_RETURN(std::vector<int32_t> img, DecodeJ2k(codestream, h.layer_end[size_t(use) - 1], shape, header));
    clock->Lap(&DecodeTimings::image);
    const std::vector<std::vector<double>> corners = DequantizeCorners(corner_q, h.box);
    SM_RETURN_IF_ERROR(Reconstruct(P, maps, img, corners, h.ResidualBox(), fixed, positions));
    if (frames != nullptr) {
      // The attribute predictions read the first control layer's surfaces.
      std::vector<int32_t> first;
      if (frames->with_normals && use > 1) {
        clock->Lap(&DecodeTimings::surfaces);
        SM_ASSIGN_OR_RETURN(first, DecodeJ2k(codestream, h.layer_end[0], shape, header));
        clock->Lap(&DecodeTimings::image);
      }
      SurfaceFramesOf(P, maps,
                      frames->with_normals ? PatchControlPoints(P, use > 1 ? first : img, corners, h.ResidualBox())
                                           : std::vector<std::vector<double>>(),
                      layout.num_welded, frames);
    }
  }
  // Control points far outside their box (only a damaged stream has them)
  // can take a surface past the binary32 range.
  for (float x : *positions) {
    if (!std::isfinite(x)) return Corrupt("control: a decoded position is not finite");
  }
  clock->Lap(&DecodeTimings::surfaces);
  // 4. Refinement layers (refine/refine.h); DecodeRefinement checks the
  // positions it writes.
  if (refine_layers > 0) {
    if (options.base_perturbation > 0) PerturbBase(options.base_perturbation, positions);
    const RefineGeometry rg = BuildRefineGeometry(P.split.full, *positions, EvaluatedVertices(maps, layout.num_welded),
                                                  GeometryCodingOrder(tg, layout));
    SM_RETURN_IF_ERROR(DecodeRefinement(rg, rr, minor, truncated_last, refine_layers, positions));
    clock->Lap(&DecodeTimings::refine);
  }
  return Status::Ok();
}

}  // namespace splinemesh
