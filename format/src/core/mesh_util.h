// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Index conventions shared by the codec. A face f owns corners 3f, 3f+1, 3f+2;
// corner c also names the half-edge from the vertex at c to the vertex at
// Next(c). Faces are counter-clockwise.
#ifndef SPLINEMESH_CORE_MESH_UTIL_H_
#define SPLINEMESH_CORE_MESH_UTIL_H_

#include <cstdint>

namespace splinemesh {

using VertexId = uint32_t;  // a vertex (of whichever mesh the context names)
using FaceId = uint32_t;    // a triangle
using CornerId = uint32_t;  // 3 * face + {0,1,2}; also the half-edge leaving that corner

constexpr uint32_t kInvalidId = 0xFFFFFFFFu;

inline CornerId NextCorner(CornerId c) { return c % 3 == 2 ? c - 2 : c + 1; }
inline CornerId PrevCorner(CornerId c) { return c % 3 == 0 ? c + 2 : c - 1; }
inline FaceId FaceOf(CornerId c) { return c / 3; }

// Hard caps that keep a decoder's allocations sane whatever a stream declares.
constexpr uint64_t kMaxVertices = 1u << 28;
constexpr uint64_t kMaxFaces = 1u << 29;

}  // namespace splinemesh

#endif  // SPLINEMESH_CORE_MESH_UTIL_H_
