// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// OBJ, PLY and STL reading and OBJ / PLY writing of single triangle meshes
// with optional per-vertex normals, texture coordinates and colours.
// Polygons are triangulated as fans on input. Safe on untrusted files:
// malformed input is a Status, never a crash.
#ifndef SPLINEMESH_CONVERTER_MESH_IO_H_
#define SPLINEMESH_CONVERTER_MESH_IO_H_

#include <cstdint>
#include <string>
#include <vector>

#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

struct MeshData {
  std::vector<float> positions;   // #V by 3
  std::vector<float> normals;     // #V by 3, or empty
  std::vector<float> texcoords;   // #V by 2 in glTF convention (v down), or empty
  std::vector<float> colors;      // #V by 4, RGBA in [0, 1], or empty
  std::vector<uint32_t> indices;  // #F by 3, counter-clockwise
  // Things the reader converted or could not keep (materials, lines, ...),
  // one sentence each, for the user.
  std::vector<std::string> notes;

  uint32_t num_vertices() const { return uint32_t(positions.size() / 3); }
  uint32_t num_faces() const { return uint32_t(indices.size() / 3); }
};

// Positions and triangles only, bitwise-equal positions welded into one
// vertex and vertices no triangle uses dropped (in first-use order): the
// input every codec gets in compare and the benchmarks (Draco drops unused
// vertices, so this keeps the comparison fair).
Mesh WeldedMesh(const MeshData& mesh);

// Reads by file extension (.obj, .ply, .stl; case-insensitive).
Result<MeshData> ReadMeshFile(const std::string& path);
Result<MeshData> ReadObj(const std::string& text);
Result<MeshData> ReadPly(const std::string& bytes);
Result<MeshData> ReadStl(const std::string& bytes);

// Writes by file extension (.obj or .ply).
Status WriteMeshFile(const std::string& path, const MeshData& mesh);
std::string WriteObj(const MeshData& mesh);
std::string WritePly(const MeshData& mesh);  // binary little-endian

// Whole-file helpers.
Result<std::string> ReadFileBytes(const std::string& path);
Status WriteFileBytes(const std::string& path, const std::string& bytes);
std::string LowercaseExtension(const std::string& path);  // ".obj", "" if none

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_MESH_IO_H_
