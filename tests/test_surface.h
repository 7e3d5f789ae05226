// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Stage tests that work on the codec's Surface directly, without the TG
// coder: the surface of a generated mesh and the disc of all its faces.
#ifndef SPLINEMESH_TESTS_TEST_SURFACE_H_
#define SPLINEMESH_TESTS_TEST_SURFACE_H_

#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "bspline/patch_disc.h"
#include "connectivity/surface.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh::test {

// The surface of a mesh whose indices are its vertex ids (welded id =
// vertex id), with the adjacency across its edges.
inline Surface SurfaceOf(const Mesh& m) {
  Surface s;
  s.num_vertices = m.num_vertices();
  s.corners = m.indices;
  s.opposite.assign(m.indices.size(), kInvalidId);
  for (uint32_t v = 0; v < s.num_vertices; ++v) s.welded_of.push_back(WeldedVertex(v));
  std::map<std::pair<uint32_t, uint32_t>, CornerId> edge_corner;  // directed edge (a, b) -> corner opposite it
  for (CornerId c = 0; c < m.indices.size(); ++c) {
    const uint32_t f = c / 3, k = c % 3;
    edge_corner[{m.indices[3 * f + (k + 1) % 3], m.indices[3 * f + (k + 2) % 3]}] = c;
  }
  for (const auto& [e, c] : edge_corner) {
    auto it = edge_corner.find({e.second, e.first});
    if (it != edge_corner.end()) s.opposite[c] = it->second;
  }
  FillVertexCorners(&s);
  return s;
}

// Every face of the mesh as one patch, uncut.
inline PatchDisc WholeDisc(const Mesh& m) {
  const Surface s = SurfaceOf(m);
  std::vector<FaceId> faces(m.num_faces());
  std::iota(faces.begin(), faces.end(), 0u);
  return BuildPatchDisc(s, std::vector<uint32_t>(faces.size(), 0), 0, faces, std::vector<uint8_t>(s.corners.size(), 0));
}

}  // namespace splinemesh::test

#endif  // SPLINEMESH_TESTS_TEST_SURFACE_H_
