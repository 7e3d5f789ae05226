// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The surface the B-spline mode and the refinement layers work on, known to
// encoder and decoder alike once connectivity is decoded: the TG faces
// without dummy vertices, in conquest order, over TG vertex ids, with the
// adjacency across their edges. (bspline/patch_disc.h cuts it into discs.)
#ifndef SPLINEMESH_CONNECTIVITY_SURFACE_H_
#define SPLINEMESH_CONNECTIVITY_SURFACE_H_

#include <cstdint>
#include <vector>

#include "connectivity/tg_coder.h"
#include "connectivity/topology.h"
#include "core/index.h"
#include "core/mesh_util.h"
#include "splinemesh/status.h"

namespace splinemesh {

struct Surface {
  uint32_t num_vertices = 0;         // TG vertex id space (dummies included, never used)
  std::vector<VertexId> corners;     // #F by 3 TG vertex ids
  std::vector<CornerId> opposite;    // per corner: the corner across the edge opposite it, or kInvalidId
  IndexMap<TgVertex, WeldedVertex> welded_of;  // per TG vertex (invalid for dummies)
  std::vector<uint32_t> vertex_start, vertex_corners;  // TG vertex -> its corners (CSR)

  uint32_t num_faces() const { return uint32_t(corners.size() / 3); }
  // The welded vertex at corner c, as an index into positions.
  uint32_t welded_at(CornerId c) const { return welded_of[TgVertex(corners[c])].value(); }
};

Surface BuildSurface(const TgConnectivity& tg, const Layout& layout);

// Fills vertex_start and vertex_corners from num_vertices and corners.
void FillVertexCorners(Surface* s);

// Connected components across the surface's edges: a component id per face,
// numbered in order of their first face. `count` gets the number.
std::vector<uint32_t> SurfaceComponents(const Surface& s, uint32_t* count);

// The surface restricted to the faces with keep[f] set, in the same order;
// the vertex ids (TG ids) are unchanged.
Surface SubSurface(const Surface& s, const std::vector<uint8_t>& keep);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONNECTIVITY_SURFACE_H_
