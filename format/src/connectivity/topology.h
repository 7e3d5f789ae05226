// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The topology section: everything between the manifold the Touma-Gotsman
// coder saw and the mesh the user gave.
//   glue        TG vertices that are copies (from non-manifold cuts) of an
//               earlier welded vertex;
//   loose       welded vertices in no non-degenerate face (isolated vertices);
//   degenerate  faces with a repeated welded vertex, in welded ids;
//   copies      per welded vertex, how many decoded vertices share its
//               position (seams in UV, normals, ...);
//   corners     per decoded corner, which of its welded vertex's copies it
//               uses (move-to-front coded; free when a vertex has one copy).
//
// Welded vertices are numbered in the order the TG decoder first meets them,
// then the loose ones. Decoded vertices are the copies of welded vertex 0,
// then of welded vertex 1, ... Decoded faces are the TG faces without dummy
// vertices, in conquest order, then the degenerate faces.
#ifndef SPLINEMESH_CONNECTIVITY_TOPOLOGY_H_
#define SPLINEMESH_CONNECTIVITY_TOPOLOGY_H_

#include <cstdint>
#include <vector>

#include "connectivity/tg_coder.h"
#include "core/index.h"
#include "core/mesh_util.h"
#include "splinemesh/status.h"

namespace splinemesh {

class ByteReader;
class ByteWriter;

struct Layout {
  uint32_t num_welded = 0;
  uint32_t num_loose = 0;
  IndexMap<TgVertex, WeldedVertex> welded_of;        // per TG vertex; invalid for dummies
  std::vector<uint32_t> master;                      // per welded vertex: the TG vertex that introduced it, or kInvalidId
  IndexMap<WeldedVertex, OutputVertex> first_output; // per welded vertex + 1: first decoded vertex (prefix sums of copies)
  std::vector<uint32_t> output_faces;   // #F by 3 decoded vertex ids
  std::vector<uint32_t> welded_faces;   // the same faces in welded ids
  std::vector<FaceId> tg_face;          // per decoded face from TG: its TG face; kInvalidId for degenerate ones
  uint32_t num_glued = 0;
  uint32_t num_degenerate = 0;

  uint32_t num_output_vertices() const { return first_output.empty() ? 0 : first_output.back().value(); }
  // The decoded copies of welded vertex w: [first, end).
  OutputVertex first_copy(WeldedVertex w) const { return first_output[w]; }
  OutputVertex end_copy(WeldedVertex w) const { return first_output[w + 1]; }
};

// Encoder side. `welded_of_mesh_vertex[v]` is the input-welded id of manifold
// vertex v; `welded_of_input[i]` the input-welded id of input vertex i;
// `input_indices` the input faces; `mesh_face_input[f]` the input face of
// manifold face f; `degenerate_input` the input faces left out of the manifold.
struct TopologyEncoderInput {
  const TgConnectivity* tg;
  const std::vector<uint32_t>* welded_of_mesh_vertex;  // manifold (real) vertex -> input-welded id
  const std::vector<uint32_t>* welded_of_input;        // input vertex -> input-welded id
  uint32_t num_input_welded;
  const std::vector<uint32_t>* input_indices;
  const std::vector<uint32_t>* mesh_face_input;         // manifold real face -> input face
  const std::vector<uint32_t>* degenerate_input;        // input faces, in input order
};

// Writes the section payload; fills `layout`, `vertex_map` (decoded vertex ->
// input vertex) and `face_map` (decoded face -> input face), plus
// `welded_input_of` (welded id -> input-welded id).
Status EncodeTopology(const TopologyEncoderInput& in, ByteWriter* out, Layout* layout,
                      std::vector<uint32_t>* vertex_map, std::vector<uint32_t>* face_map,
                      std::vector<uint32_t>* welded_input_of);

// Decoded positions (3 per output vertex, `num_output` of them) from welded
// ones: every copy of a welded vertex gets its position.
std::vector<float> OutputPositions(const Layout& layout, const std::vector<float>& welded, uint32_t num_output);
// The same for 3 doubles per welded vertex (the surfaces' normals).
std::vector<double> OutputNormals(const Layout& layout, const std::vector<double>& welded);
// The same for one byte per welded vertex (BsplineStats::vertex_wedges).
std::vector<uint8_t> OutputVertexBytes(const Layout& layout, const std::vector<uint8_t>& welded, uint32_t num_output);
// Per output vertex: 1 if it is not the first copy of its welded vertex.
std::vector<uint8_t> LaterCopies(const Layout& layout);

// The topology section's header; the range-coded rest follows it to the
// end of the section.
struct TopologyHeader {
  uint64_t num_glued = 0;       // vertex copies glued back (non-manifold cuts)
  uint64_t num_loose = 0;       // welded vertices in no manifold face
  uint64_t num_degenerate = 0;  // faces with a repeated welded vertex

  void Write(ByteWriter* w) const;
  // Checks the counts against the connectivity's vertices, the welded
  // vertices and the faces. Safe on untrusted input.
  Status Read(ByteReader* r, uint64_t max_glued, uint64_t max_loose, uint64_t max_degenerate);
};

// Decoder side. Safe on untrusted input; `num_vertices` / `num_faces` /
// `num_welded` are the header's declared totals, checked here.
Status DecodeTopology(ByteReader* in, const TgConnectivity& tg, uint32_t num_vertices, uint32_t num_faces,
                      uint32_t num_welded, Layout* layout);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONNECTIVITY_TOPOLOGY_H_
