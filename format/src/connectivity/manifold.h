// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Cutting an arbitrary triangle set into an oriented 2-manifold that the
// Touma-Gotsman coder accepts, and closing its boundaries with one dummy
// vertex per boundary loop (Touma and Gotsman 1998, section 3).
//
// Non-manifold edges (more than two faces, or two faces with the same
// direction) keep at most one pairing of opposite half-edges each, in face
// order; the rest become boundary. Every vertex is then split into one copy
// per fan of faces connected through paired edges, so each copy is manifold.
// `source` records which input vertex every copy came from: the glue that the
// decoder uses to merge the copies back.
#ifndef SPLINEMESH_CONNECTIVITY_MANIFOLD_H_
#define SPLINEMESH_CONNECTIVITY_MANIFOLD_H_

#include <cstdint>
#include <vector>

#include "core/mesh_util.h"

namespace splinemesh {

struct ManifoldMesh {
  uint32_t num_vertices = 0;           // copies, then (after Close) dummy vertices
  uint32_t num_real_vertices = 0;      // copies only
  uint32_t num_real_faces = 0;         // faces that came from the input
  std::vector<VertexId> corners;       // #F by 3 vertex ids; real faces first, then dummy faces
  std::vector<CornerId> twin;          // per half-edge: the opposite half-edge, kInvalidId on a boundary
  std::vector<VertexId> source;        // per real vertex: input vertex it is a copy of
  std::vector<uint32_t> source_face;   // per real face: index into the input face list

  uint32_t num_faces() const { return uint32_t(corners.size() / 3); }
  bool IsDummy(VertexId v) const { return v >= num_real_vertices; }
};

// The input faces in welded ids (`welded_of_input` per input vertex), split
// into those the manifold takes and those with a repeated welded vertex,
// which stay out of it (topology codes them apart).
struct WeldedFaces {
  std::vector<VertexId> faces;      // #F by 3 welded ids, faces without a repeated vertex
  std::vector<uint32_t> input_face; // per such face: its input face
  std::vector<uint32_t> degenerate; // the other input faces, increasing
};
WeldedFaces SetDegenerateApart(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& welded_of_input);

// `faces`: #F by 3 vertex ids in [0, num_vertices), no face with a repeated
// vertex (callers remove degenerate faces first).
ManifoldMesh CutToManifold(uint32_t num_vertices, const std::vector<VertexId>& faces);

// Adds a dummy vertex and a fan of dummy faces for every boundary loop, so
// that every half-edge has a twin. Returns the number of loops closed.
uint32_t CloseBoundaries(ManifoldMesh* mesh);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONNECTIVITY_MANIFOLD_H_
