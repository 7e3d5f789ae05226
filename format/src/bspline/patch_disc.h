// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Patches partition the surface's faces (connectivity/surface.h). A patch
// becomes a topological disc for parameterization by cutting some of its
// interior edges: its corners are grouped into wedges (copies of a vertex on
// either side of a cut) and the wedges with the patch's faces form the disc
// that is mapped to the square (bspline/parameterization.h).
#ifndef SPLINEMESH_BSPLINE_PATCH_DISC_H_
#define SPLINEMESH_BSPLINE_PATCH_DISC_H_

#include <cstdint>
#include <vector>

#include "connectivity/surface.h"
#include "core/index.h"
#include "core/mesh_util.h"

namespace splinemesh {

// One patch as a disc (or what it is, if it is not one yet).
struct PatchDisc {
  std::vector<FaceId> faces;            // surface faces, increasing
  std::vector<uint32_t> corner_wedge;   // per face in `faces`, 3 wedge ids (local)
  IndexMap<Wedge, TgVertex> wedge_vertex;  // per wedge: its TG vertex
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
// `local_index` (LocalFaceIndex), when given, saves searching `faces` for
// each neighbour face; the result is the same.
PatchDisc BuildPatchDisc(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
                         const std::vector<FaceId>& faces, const std::vector<uint8_t>& cut,
                         const std::vector<uint32_t>* local_index = nullptr);

// Faces of each patch, increasing (patch labels must be < num_patches).
std::vector<std::vector<FaceId>> FacesByPatch(const std::vector<uint32_t>& face_patch, uint32_t num_patches);

// Per surface face, its position in its patch's list of FacesByPatch.
std::vector<uint32_t> LocalFaceIndex(const std::vector<std::vector<FaceId>>& faces_by_patch, size_t num_faces);

// Marks the edges of a vertex path as cut, inside `patch`. Returns false if
// two consecutive vertices share no edge of the patch.
bool CutPath(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
             const std::vector<VertexId>& path, std::vector<uint8_t>* cut);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_PATCH_DISC_H_
