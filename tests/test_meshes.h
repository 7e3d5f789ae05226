// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Generated meshes for tests, and exact connectivity comparison.
#ifndef SPLINEMESH_TESTS_TEST_MESHES_H_
#define SPLINEMESH_TESTS_TEST_MESHES_H_

#include <string>
#include <utility>
#include <vector>

#include "splinemesh/splinemesh.h"

namespace splinemesh::test {

Mesh UvSphere(int rings, int segments, float radius = 1.0f);
Mesh Icosphere(int subdivisions);
Mesh Torus(int major, int minor, float r_major = 1.0f, float r_minor = 0.35f);
// A thick plate with `holes` holes: closed, genus = holes.
Mesh HolePlate(int holes, int cells_per_hole = 6);
Mesh SharedRimPillow(int n);         // closed, with vertex pairs joined by two edges
Mesh Disc(int rings, int segments);  // open, one boundary loop
Mesh Grid(int nx, int ny);           // open square
Mesh Concat(const std::vector<Mesh>& parts, float spacing = 3.0f);

// Non-manifold and otherwise irregular inputs.
Mesh FinEdge(int fins);             // `fins` triangles sharing one edge
Mesh Bowtie();                      // two fans touching at a vertex
Mesh WithDegenerateFaces();         // sphere plus faces with repeated vertices
Mesh WithDuplicateFaces();          // sphere plus a repeated face and a reversed copy
Mesh WithIsolatedVertices();        // torus plus vertices no face uses
Mesh WithFlippedFace();             // sphere with one face reversed
Mesh Mobius(int segments);          // non-orientable strip
Mesh SplitSeams();                  // sphere whose vertices are duplicated along a seam (same position)
Mesh SingleTriangle();
Mesh Tetrahedron();
Mesh Pillow();                      // two faces on three vertices, back to back

// All of the above, named, for parameterized tests.
std::vector<std::pair<std::string, Mesh>> AllGeneratedMeshes();

// Exact connectivity check: decoded face j must be input face face_map[j]
// with vertices mapped through vertex_map, up to a rotation of its corners.
// Returns an empty string on success, else a description of the first
// difference.
std::string CompareConnectivity(const Mesh& input, const Mesh& decoded, const std::vector<uint32_t>& vertex_map,
                                const std::vector<uint32_t>& face_map);

// Multiset comparison of triangles (rotation-normalized) after mapping the
// decoded vertices through vertex_map: independent of face_map.
bool SameTriangleSet(const Mesh& input, const Mesh& decoded, const std::vector<uint32_t>& vertex_map);

// Per-vertex errors: MaxVertexError and RmsVertexError in metrics/scale.h.

// Vertices that shared a position in the input must share one after
// decoding (no cracks): empty on success, else the first that does not.
std::string CrackedVertex(const Mesh& input, const std::vector<float>& decoded, const std::vector<uint32_t>& vertex_map);

// The input's bounding-box diagonal.
double Diagonal(const Mesh& mesh);

}  // namespace splinemesh::test

#endif  // SPLINEMESH_TESTS_TEST_MESHES_H_
