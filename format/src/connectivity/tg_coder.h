// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Touma-Gotsman connectivity coding of a closed oriented manifold (boundaries
// already closed with dummy vertices): the degrees of added vertices and the
// rare split / merge operations, arithmetic coded with adaptive contexts.
// The conquest itself lives in tg_state.h.
#ifndef SPLINEMESH_CONNECTIVITY_TG_CODER_H_
#define SPLINEMESH_CONNECTIVITY_TG_CODER_H_

#include <cstdint>
#include <vector>

#include "connectivity/manifold.h"
#include "core/mesh_util.h"
#include "splinemesh/status.h"

namespace splinemesh {

class ByteReader;
class ByteWriter;

// What both sides know once connectivity is coded. Vertex ids are decoded
// ids (creation order); faces keep the decoder's corner order.
struct TgConnectivity {
  uint32_t num_vertices = 0;          // including dummies
  uint32_t num_dummies = 0;
  uint32_t num_components = 0;
  std::vector<VertexId> faces;        // #F by 3, dummy faces included
  std::vector<CornerId> opposite;     // per corner
  std::vector<uint8_t> dummy;         // per vertex
  // Encoder only: decoded vertex -> mesh vertex; decoded face -> the mesh
  // corner its first corner stands for (the others follow in order).
  std::vector<VertexId> mesh_vertex;
  std::vector<CornerId> mesh_corner;
  // Statistics (both sides).
  uint32_t num_splits = 0, num_merges = 0, num_jumps = 0;
};

// The connectivity section's header; the range-coded conquest follows it
// to the end of the section.
struct ConnectivityHeader {
  uint64_t num_vertices = 0;  // dummies included
  uint64_t num_dummies = 0;
  uint64_t num_faces = 0;     // dummy faces included
  uint64_t num_components = 0;

  void Write(ByteWriter* w) const;
  // Checks the counts against the format's caps and each other. Safe on
  // untrusted input.
  Status Read(ByteReader* r);
};

// `mesh` must be closed (CloseBoundaries) with dummy vertices at ids >=
// mesh.num_real_vertices. Appends the section payload to `out`.
Status EncodeTgConnectivity(const ManifoldMesh& mesh, ByteWriter* out, TgConnectivity* result);

// Reads a payload written by EncodeTgConnectivity. Safe on untrusted input.
Status DecodeTgConnectivity(ByteReader* in, TgConnectivity* result);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONNECTIVITY_TG_CODER_H_
