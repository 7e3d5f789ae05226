// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The codecs splinemesh is compared with, run in-process on positions and
// triangles only:
//  - Draco through libdraco, configured as `draco_encoder -cl N -qp Q`
//    does: edgebreaker, speed 10 - N, positions quantized to Q bits;
//  - meshoptimizer's index and vertex codecs as EXT_meshopt_compression
//    uses them (gltfpack's pipeline: vertex cache and fetch optimization,
//    positions quantized to N bits on the bounding box's largest side and
//    stored as 4 x uint16), raw and followed by zstd (level 19).
#ifndef SPLINEMESH_CONVERTER_BASELINES_H_
#define SPLINEMESH_CONVERTER_BASELINES_H_

#include <cstdint>
#include <vector>

#include "mesh_io.h"
#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

// Encodes positions and triangles only; with `qn` > 0 also the mesh's
// first 3-component normal attribute, quantized to qn bits (Draco's
// -qn). Returns an empty vector on failure.
std::vector<uint8_t> DracoEncode(const Mesh& mesh, int compression_level, int qp, int qn = 0);
// Decodes a Draco mesh; false on failure.
bool DracoDecode(const std::vector<uint8_t>& bytes, Mesh* mesh);
// The same with its normals, texture coordinates and colours (RGBA; RGB
// gets alpha 1), each empty when the stream has none.
bool DracoDecodeData(const std::vector<uint8_t>& bytes, MeshData* mesh);

struct MeshoptEncoded {
  std::vector<uint8_t> index_bytes, vertex_bytes;  // meshopt_encodeIndexBuffer / meshopt_encodeVertexBuffer
  uint32_t vertex_count = 0, index_count = 0;
  float origin[3] = {0, 0, 0};
  float scale = 0;   // position = origin + q * scale
  size_t zstd_bytes = 0;  // both buffers compressed with zstd -19 (concatenated)
  std::vector<uint32_t> vertex_map;  // not coded: decoded vertex i is input vertex vertex_map[i]
  size_t bytes() const { return index_bytes.size() + vertex_bytes.size(); }
};

// `bits` in 1..16. Fails on meshes meshoptimizer cannot take (none here).
Result<MeshoptEncoded> MeshoptEncode(const Mesh& mesh, int bits);
Result<Mesh> MeshoptDecode(const MeshoptEncoded& encoded);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_BASELINES_H_
