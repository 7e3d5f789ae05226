// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Encoder side of the B-spline mode: cutting the surface into patches that
// are topological discs (paper section 2.1).
//
// The dual graph of the faces is partitioned with METIS (Karypis and Kumar,
// "A fast and high quality multilevel scheme for partitioning irregular
// graphs", 1998) under two balance constraints, the summed |Gaussian
// curvature| of each face's vertices and the face count, minimizing the
// summed cut cost 1 / |n1 x n2| of the edges between patches, so that cuts
// prefer creases. Patches are then split into connected components; a patch
// that has a handle or no boundary is bisected again (METIS) until it has
// neither; several boundary loops are joined by cuts along shortest paths;
// and optionally a cut runs from the boundary to the interior vertex of
// highest |Gaussian curvature| so that caps open up (tube-like patches).
#ifndef SPLINEMESH_BSPLINE_SEGMENTATION_H_
#define SPLINEMESH_BSPLINE_SEGMENTATION_H_

#include <cstdint>
#include <vector>

#include "bspline/patch_disc.h"
#include "connectivity/surface.h"
#include "splinemesh/status.h"

namespace splinemesh {

struct SegmentationOptions {
  uint32_t patches = 50;
  // Cut from the boundary to the highest-curvature interior vertex when a
  // patch's interior |Gaussian curvature| exceeds this (radians); < 0: never.
  double cap_cut_curvature = 1.0;
};

struct Segmentation {
  uint32_t num_patches = 0;
  std::vector<uint32_t> face_patch;  // per surface face
  std::vector<uint8_t> cut;          // per surface corner: the edge opposite it is cut
  // Cut paths per patch, as TG vertex sequences (what the stream codes).
  std::vector<std::vector<std::vector<VertexId>>> cut_paths;
};

// `positions`: per welded vertex, 3 floats.
Result<Segmentation> SegmentSurface(const Surface& s, const std::vector<float>& positions,
                                    const SegmentationOptions& options);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_SEGMENTATION_H_
