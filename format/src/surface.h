// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The surface the B-spline mode works on, known to encoder and decoder alike
// once connectivity is decoded: the TG faces without dummy vertices, in
// conquest order, over TG vertex ids, with the adjacency across their edges.
//
// Patches partition its faces. A patch becomes a topological disc for
// parameterization by cutting some of its interior edges: its corners are
// grouped into wedges (copies of a vertex on either side of a cut) and the
// wedges with the patch's faces form the disc that is mapped to the square.
#ifndef SPLINEMESH_SURFACE_H_
#define SPLINEMESH_SURFACE_H_

#include <cstdint>
#include <vector>

#include "mesh_util.h"
#include "splinemesh/status.h"
#include "tg_coder.h"
#include "topology.h"

namespace splinemesh {

struct Surface {
  uint32_t num_vertices = 0;         // TG vertex id space (dummies included, never used)
  std::vector<VertexId> corners;     // #F by 3 TG vertex ids
  std::vector<CornerId> opposite;    // per corner: the corner across the edge opposite it, or kInvalidId
  std::vector<uint32_t> welded_of;   // per TG vertex: welded id (kInvalidId for dummies)
  std::vector<uint32_t> vertex_start, vertex_corners;  // TG vertex -> its corners (CSR)

  uint32_t num_faces() const { return uint32_t(corners.size() / 3); }
};

Surface BuildSurface(const TgConnectivity& tg, const Layout& layout);

// Connected components across the surface's edges: a component id per face,
// numbered in order of their first face. `count` gets the number.
std::vector<uint32_t> SurfaceComponents(const Surface& s, uint32_t* count);

// The surface restricted to the faces with keep[f] set, in the same order;
// the vertex ids (TG ids) are unchanged.
Surface SubSurface(const Surface& s, const std::vector<uint8_t>& keep);

// One patch as a disc (or what it is, if it is not one yet).
struct PatchDisc {
  std::vector<FaceId> faces;            // surface faces, increasing
  std::vector<uint32_t> corner_wedge;   // per face in `faces`, 3 wedge ids (local)
  std::vector<VertexId> wedge_vertex;   // per wedge: TG vertex
  std::vector<std::vector<uint32_t>> loops;  // boundary loops, wedge ids in order (interior on the left)
  int euler = 0;                        // V - E + F of the wedge mesh
  uint32_t components = 0;              // face classes joined across inner edges

  uint32_t num_wedges() const { return uint32_t(wedge_vertex.size()); }
  // Connected, one boundary loop, Euler characteristic 1. (Without the
  // connectivity test a disc plus a torus would pass.)
  bool is_disc() const { return euler == 1 && loops.size() == 1 && components == 1; }
  // Genus of the wedge mesh: (2 - euler - loops) / 2.
  int genus() const { return (2 - euler - int(loops.size())) / 2; }
};

// Builds the wedge mesh of the faces labelled `patch`: corners around a
// vertex are joined across edges that are inside the patch and not cut.
// `cut[c]` marks the edge opposite corner c (both sides must be marked).
PatchDisc BuildPatchDisc(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
                         const std::vector<FaceId>& faces, const std::vector<uint8_t>& cut);

// Faces of each patch, increasing (patch labels must be < num_patches).
std::vector<std::vector<FaceId>> FacesByPatch(const std::vector<uint32_t>& face_patch, uint32_t num_patches);

}  // namespace splinemesh

#endif  // SPLINEMESH_SURFACE_H_
