// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The size of a mesh and the per-vertex errors that rate control, reports,
// benches and tests measure against it, in one place (header-only, so that
// the codec's tests use it without linking Embree).
#ifndef SPLINEMESH_METRICS_SCALE_H_
#define SPLINEMESH_METRICS_SCALE_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "splinemesh/splinemesh.h"

namespace splinemesh {

// The bounding box of a set of positions: its largest side and its
// diagonal (0 for none).
struct MeshScale {
  double side = 0, diagonal = 0;
};

namespace scale_internal {
template <typename Each>
MeshScale BoxScale(Each each) {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  each([&](const float* p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = any ? std::min(lo[k], double(p[k])) : double(p[k]);
      hi[k] = any ? std::max(hi[k], double(p[k])) : double(p[k]);
    }
    any = true;
  });
  MeshScale sc;
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    sc.side = std::max(sc.side, hi[k] - lo[k]);
    d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  sc.diagonal = std::sqrt(d2);
  return sc;
}
}  // namespace scale_internal

// The box of every position.
inline MeshScale ScaleOf(const Mesh& mesh) {
  return scale_internal::BoxScale([&](auto&& f) {
    for (size_t v = 0; v < mesh.positions.size() / 3; ++v) f(&mesh.positions[3 * v]);
  });
}

// The box of the vertices the triangles use (what the surface metrics
// measure against).
inline MeshScale UsedScale(const Mesh& mesh) {
  return scale_internal::BoxScale([&](auto&& f) {
    for (uint32_t i : mesh.indices) f(&mesh.positions[3 * size_t(i)]);
  });
}

// The squared distance of decoded vertex v (3 floats each in `decoded`)
// from input vertex vertex_map[v].
inline double VertexDistance2(const Mesh& input, const std::vector<float>& decoded,
                              const std::vector<uint32_t>& vertex_map, size_t v) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = double(decoded[3 * v + k]) - double(input.positions[3 * size_t(vertex_map[v]) + k]);
    d2 += d * d;
  }
  return d2;
}

// The farthest a decoded vertex lies from its input vertex, in input units.
inline double MaxVertexError(const Mesh& input, const std::vector<float>& decoded,
                             const std::vector<uint32_t>& vertex_map) {
  double worst = 0;
  for (size_t v = 0; v < vertex_map.size(); ++v) worst = std::max(worst, VertexDistance2(input, decoded, vertex_map, v));
  return std::sqrt(worst);
}

// The root mean square of the same distances (0 for no vertex).
inline double RmsVertexError(const Mesh& input, const std::vector<float>& decoded,
                             const std::vector<uint32_t>& vertex_map) {
  double s = 0;
  for (size_t v = 0; v < vertex_map.size(); ++v) s += VertexDistance2(input, decoded, vertex_map, v);
  return vertex_map.empty() ? 0 : std::sqrt(s / double(vertex_map.size()));
}

// The error of N-bit quantization (qp N) relative to the diagonal: half the
// diagonal of a quantization cell on the largest side, the farthest a
// vertex moves.
inline double QuantizationError(const Mesh& mesh, int qp) {
  const MeshScale sc = ScaleOf(mesh);
  if (sc.diagonal <= 0 || qp < 1) return 0;
  return std::sqrt(3.0) / 2 * sc.side / double((1 << qp) - 1) / sc.diagonal;
}

}  // namespace splinemesh

#endif  // SPLINEMESH_METRICS_SCALE_H_
