// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Vertex attributes next to Draco's, for `splinemesh compare` and the
// assets bench: the error of decoded normals, texture coordinates and
// colours against the input, and one run per codec at gltf-transform's
// Draco precisions (normal 10, texcoord 12, colour 8 bits; positions at
// -qp) with each attribute's bytes.
#ifndef SPLINEMESH_EVALUATION_ATTRIBUTE_COMPARE_H_
#define SPLINEMESH_EVALUATION_ATTRIBUTE_COMPARE_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh_io.h"

namespace splinemesh {

// Normal angle (degrees), texture coordinate error (in units of the
// reference's largest UV range side) and colour error (largest component
// difference, colours in [0, 1]) of `test` against `ref`: each vertex of
// `test` is matched with the vertices of `ref` nearest to it in position
// (within a millionth of the diagonal of the nearest; several at a seam),
// and takes the smallest error among them. -1: not measured (one of the two
// lacks the attribute). With `map` (test vertex -> ref vertex, as
// EncodedMesh::vertex_map), each vertex is compared with its own instead.
struct AttributeErrors {
  double normal_max = -1, normal_mean = -1, uv_max = -1, uv_mean = -1, color_max = -1;
};
AttributeErrors MeasureAttributes(const MeshData& ref, const MeshData& test,
                                  const std::vector<uint32_t>* map = nullptr);

// One codec's run on a mesh with its attributes.
struct AttributeRun {
  std::string codec;      // "splinemesh tg", "splinemesh bspline", "draco"
  std::string parameter;  // its settings
  size_t bytes = 0;       // the whole stream; 0: failed (see note)
  struct Part {
    std::string attribute;  // "normal", "texcoord", "color"
    size_t bytes = 0;       // splinemesh: its section entry and payload; Draco: the stream with it less without it
    std::string predictor;  // splinemesh's choice; empty for Draco
  };
  std::vector<Part> parts;
  AttributeErrors errors;
  std::string note;
};

// splinemesh in mode tg at `qp` and in mode bspline at its defaults, and
// libdraco at -cl 7 (draco_encoder's default) and `qp`, all at qn 10, qt 12,
// qc 8, on `data`'s vertices as they are (seams kept). Empty when `data`
// has no normals, texture coordinates or colours.
std::vector<AttributeRun> CompareAttributes(const MeshData& data, int qp = 14);

// The stdout table of those runs (bytes and bits per vertex per attribute,
// errors).
std::string AttributeTable(const std::vector<AttributeRun>& runs, uint32_t vertices);

}  // namespace splinemesh

#endif  // SPLINEMESH_EVALUATION_ATTRIBUTE_COMPARE_H_
