// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// From the decoded patches and control sections to welded positions: the
// decoder's last stage, and the encoder's picture of what the decoder will
// have (the same functions, so the two cannot differ). Each patch is
// parameterized from connectivity alone (bspline/parameterization.h), its
// control points are the bilinear surface through its corners plus the
// image's residuals, and its surface is evaluated at its wedges; a welded
// vertex in several wedges (a patch border or a cut) gets the mean of its
// evaluations, so there are no cracks.
#ifndef SPLINEMESH_BSPLINE_RECONSTRUCT_H_
#define SPLINEMESH_BSPLINE_RECONSTRUCT_H_

#include <cstdint>
#include <vector>

#include "bspline/box.h"
#include "bspline/control_image.h"
#include "bspline/parameterization.h"
#include "bspline/patches_section.h"
#include "splinemesh/status.h"

namespace splinemesh {

// The bilinear surface through a grid's four corner control points, at
// grid point (i, j); `corners` holds 12 doubles: (0,0), (n-1,0), (0,n-1),
// (n-1,n-1).
void BilinearBase(const double* corners, uint32_t n, uint32_t i, uint32_t j, double out[3]);

// A patch's n * n * 3 control points: the bilinear base through its
// decoded corners plus its dequantized residual grid.
std::vector<double> ControlPoints(const std::vector<int32_t>& residual, const std::vector<double>& corners,
                                  const Box& rbox, uint32_t n);

// Every patch's map to the square.
struct PatchMaps {
  std::vector<std::vector<double>> uv;              // per patch: (u, v) of every wedge
  std::vector<IndexMap<Wedge, WeldedVertex>> wedge_welded;  // per patch: welded vertex of every wedge
  std::vector<uint32_t> boundary;                   // per patch: wedges on its boundary loop
  std::vector<double> ms;                           // per patch: parameterization time
  std::vector<std::vector<uint32_t>> triangles;     // per patch: 3 wedges per face (with keep_triangles)
};

// Builds and parameterizes every patch's disc, patches in parallel (the
// result does not depend on the thread count). kCorrupt if a patch is not
// a disc. `faces`: FacesByPatch(P.face_patch, P.num_patches).
Status ParameterizePatches(const Patches& P, const std::vector<std::vector<FaceId>>& faces, PatchMaps* maps,
                           bool keep_triangles = false, SolverOrdering ordering = SolverOrdering::kAmd);

// Per welded vertex: 1 if some patch evaluates it.
std::vector<uint8_t> EvaluatedVertices(const PatchMaps& maps, uint32_t num_welded);

// Welded positions from every patch's control points (n * n * 3 doubles):
// the mean of a vertex's evaluations, summed in patch then wedge order, or
// `fixed` for a vertex no patch has. Patches are evaluated in parallel.
Status EvaluatePatches(const Patches& P, const PatchMaps& maps, const std::vector<std::vector<double>>& control,
                       const std::vector<float>& fixed, std::vector<float>* positions);

// What the attribute predictions of mode bspline (attributes/attributes.h,
// predictors 6 and 7) read from the patches: their maps, and the surfaces
// of the first control layer, which every decodable prefix holds, so that
// the attributes decode the same in every prefix.
struct SurfaceFrames {
  bool with_normals = true;  // input: compute `normals` (else left empty)
  // Per face of the full surface (the decoded faces before the degenerate
  // ones), per corner: its wedge's (u, v) in the face's patch; NaN for
  // faces of tg components.
  std::vector<double> corner_uv;
  // Per welded vertex: the sum over its wedges, in patch then wedge order,
  // of the unit surface normal sigma * (S_u x S_v) / |S_u x S_v| (wedges
  // where it has no length left out), sigma = -1 for a patch whose (u, v)
  // triangles have a negative summed signed area, else 1; 0 for a vertex in
  // no patch.
  std::vector<double> normals;
};

// Fills `frames` from the patches' maps (built with keep_triangles) and,
// with frames->with_normals, control points (n * n * 3 doubles each).
void SurfaceFramesOf(const Patches& P, const PatchMaps& maps, const std::vector<std::vector<double>>& control,
                     uint32_t num_welded, SurfaceFrames* frames);

// Every patch's control points from a decoded control image (ControlPoints
// on FromImage). `corners`: per patch, the 12 dequantized corner values.
std::vector<std::vector<double>> PatchControlPoints(const Patches& P, const std::vector<int32_t>& image,
                                                    const std::vector<std::vector<double>>& corners, const Box& rbox);

// The whole reconstruction from a decoded control image: PatchControlPoints,
// then EvaluatePatches.
Status Reconstruct(const Patches& P, const PatchMaps& maps, const std::vector<int32_t>& image,
                   const std::vector<std::vector<double>>& corners, const Box& rbox, const std::vector<float>& fixed,
                   std::vector<float>* positions);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_RECONSTRUCT_H_
