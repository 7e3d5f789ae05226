// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "connectivity/surface.h"

#include <algorithm>

namespace splinemesh {

void FillVertexCorners(Surface* s) {
  s->vertex_start.assign(size_t(s->num_vertices) + 1, 0);
  for (VertexId v : s->corners) ++s->vertex_start[v + 1];
  for (size_t v = 0; v < s->num_vertices; ++v) s->vertex_start[v + 1] += s->vertex_start[v];
  s->vertex_corners.resize(s->corners.size());
  std::vector<uint32_t> fill(s->vertex_start.begin(), s->vertex_start.end() - 1);
  for (CornerId c = 0; c < s->corners.size(); ++c) s->vertex_corners[fill[s->corners[c]]++] = c;
}

Surface BuildSurface(const TgConnectivity& tg, const Layout& layout) {
  Surface s;
  s.num_vertices = tg.num_vertices;
  s.welded_of = layout.welded_of;
  const uint32_t num_tg_faces = uint32_t(tg.faces.size() / 3);
  std::vector<uint32_t> surface_of(num_tg_faces, kInvalidId);
  uint32_t n = 0;
  for (FaceId t : layout.tg_face) {
    if (t == kInvalidId) continue;
    surface_of[t] = n++;
  }
  s.corners.resize(size_t(n) * 3);
  s.opposite.assign(size_t(n) * 3, kInvalidId);
  for (FaceId t = 0; t < num_tg_faces; ++t) {
    const uint32_t f = surface_of[t];
    if (f == kInvalidId) continue;
    for (int k = 0; k < 3; ++k) {
      s.corners[3 * f + k] = tg.faces[3 * t + k];
      const CornerId o = tg.opposite[3 * t + k];
      if (o != kInvalidId && surface_of[FaceOf(o)] != kInvalidId) s.opposite[3 * f + k] = 3 * surface_of[FaceOf(o)] + o % 3;
    }
  }
  FillVertexCorners(&s);
  return s;
}


std::vector<uint32_t> SurfaceComponents(const Surface& s, uint32_t* count) {
  const uint32_t nf = s.num_faces();
  std::vector<uint32_t> comp(nf, kInvalidId);
  uint32_t n = 0;
  std::vector<FaceId> stack;
  for (FaceId start = 0; start < nf; ++start) {
    if (comp[start] != kInvalidId) continue;
    comp[start] = n;
    stack.push_back(start);
    while (!stack.empty()) {
      const FaceId f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const CornerId o = s.opposite[3 * f + k];
        if (o != kInvalidId && comp[FaceOf(o)] == kInvalidId) {
          comp[FaceOf(o)] = n;
          stack.push_back(FaceOf(o));
        }
      }
    }
    ++n;
  }
  *count = n;
  return comp;
}

Surface SubSurface(const Surface& s, const std::vector<uint8_t>& keep) {
  Surface out;
  out.num_vertices = s.num_vertices;
  out.welded_of = s.welded_of;
  std::vector<uint32_t> new_of(s.num_faces(), kInvalidId);
  uint32_t n = 0;
  for (FaceId f = 0; f < s.num_faces(); ++f) {
    if (keep[f]) new_of[f] = n++;
  }
  out.corners.resize(size_t(n) * 3);
  out.opposite.assign(size_t(n) * 3, kInvalidId);
  for (FaceId f = 0; f < s.num_faces(); ++f) {
    if (new_of[f] == kInvalidId) continue;
    for (int k = 0; k < 3; ++k) {
      out.corners[3 * new_of[f] + k] = s.corners[3 * f + k];
      const CornerId o = s.opposite[3 * f + k];
      if (o != kInvalidId && new_of[FaceOf(o)] != kInvalidId) out.opposite[3 * new_of[f] + k] = 3 * new_of[FaceOf(o)] + o % 3;
    }
  }
  FillVertexCorners(&out);
  return out;
}

}  // namespace splinemesh
