// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/patch_disc.h"

#include <algorithm>

#include "core/union_find.h"

namespace splinemesh {

std::vector<std::vector<FaceId>> FacesByPatch(const std::vector<uint32_t>& face_patch, uint32_t num_patches) {
  std::vector<std::vector<FaceId>> out(num_patches);
  for (FaceId f = 0; f < face_patch.size(); ++f) out[face_patch[f]].push_back(f);
  return out;
}

std::vector<uint32_t> LocalFaceIndex(const std::vector<std::vector<FaceId>>& faces_by_patch, size_t num_faces) {
  std::vector<uint32_t> local(num_faces, kInvalidId);
  for (const std::vector<FaceId>& faces : faces_by_patch) {
    for (uint32_t i = 0; i < faces.size(); ++i) local[faces[i]] = i;
  }
  return local;
}

PatchDisc BuildPatchDisc(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
                         const std::vector<FaceId>& faces, const std::vector<uint8_t>& cut,
                         const std::vector<uint32_t>* local_index) {
  PatchDisc d;
  d.faces = faces;
  const uint32_t nf = uint32_t(faces.size());
  // Local corner 3i+k is corner k of faces[i]. Faces are increasing, so a
  // surface face is found by binary search, or in `local_index`. Only faces
  // of the patch are looked up.
  auto local_face = [&](FaceId f) -> uint32_t {
    if (local_index != nullptr) return (*local_index)[f];
    auto it = std::lower_bound(faces.begin(), faces.end(), f);
    return it != faces.end() && *it == f ? uint32_t(it - faces.begin()) : kInvalidId;
  };
  UnionFind corners(size_t(nf) * 3);
  // Components: faces joined across inner edges (a face's wedges are
  // joined through the face, wedges across inner edges, so this is also the
  // number of components of the wedge mesh).
  UnionFind face_sets(nf);
  // Is the edge opposite surface corner x inside the patch and not cut?
  auto inner = [&](CornerId x) {
    const CornerId o = s.opposite[x];
    return o != kInvalidId && face_patch[FaceOf(o)] == patch && !cut[x];
  };
  for (uint32_t i = 0; i < nf; ++i) {
    for (int k = 0; k < 3; ++k) {
      const CornerId c = 3 * faces[i] + k;
      const VertexId v = s.corners[c];
      // Across the edge opposite Next(c), which joins Prev(c) and c.
      const CornerId x = NextCorner(c);
      if (!inner(x)) continue;
      const CornerId o = s.opposite[x];
      const CornerId at_v = s.corners[NextCorner(o)] == v ? NextCorner(o) : PrevCorner(o);
      const uint32_t j = local_face(FaceOf(o));
      corners.Union(3 * i + k, 3 * j + at_v % 3);
      face_sets.Union(i, j);
    }
  }
  std::vector<uint32_t> wedge_of_root(size_t(nf) * 3, kInvalidId);
  d.corner_wedge.resize(size_t(nf) * 3);
  for (uint32_t lc = 0; lc < 3 * nf; ++lc) {
    const uint32_t r = corners.Find(lc);
    if (wedge_of_root[r] == kInvalidId) {
      wedge_of_root[r] = uint32_t(d.wedge_vertex.size());
      d.wedge_vertex.push_back(TgVertex(s.corners[3 * faces[lc / 3] + lc % 3]));
    }
    d.corner_wedge[lc] = wedge_of_root[r];
  }
  // Boundary half-edges of the wedge mesh run along their face (next ->
  // prev of the opposite corner), so the interior is on their left.
  const uint32_t nw = d.num_wedges();
  std::vector<uint32_t> next(nw, kInvalidId);
  std::vector<uint32_t> starts;
  size_t boundary = 0;
  for (uint32_t i = 0; i < nf; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (inner(3 * faces[i] + k)) continue;
      const uint32_t a = d.corner_wedge[3 * i + (k + 1) % 3], b = d.corner_wedge[3 * i + (k + 2) % 3];
      next[a] = b;  // a wedge has at most one boundary edge out (its fan is a path)
      starts.push_back(a);
      ++boundary;
    }
  }
  std::vector<uint8_t> seen(nw, 0);
  for (uint32_t a : starts) {
    if (seen[a]) continue;
    std::vector<uint32_t> loop;
    uint32_t w = a;
    while (w != kInvalidId && !seen[w]) {
      seen[w] = 1;
      loop.push_back(w);
      w = next[w];
    }
    d.loops.push_back(std::move(loop));
  }
  const int64_t edges = (3 * int64_t(nf) + int64_t(boundary)) / 2;
  d.euler = int(int64_t(nw) - edges + int64_t(nf));
  for (uint32_t i = 0; i < nf; ++i) d.components += face_sets.Find(i) == i ? 1 : 0;
  return d;
}

bool CutPath(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
             const std::vector<VertexId>& path, std::vector<uint8_t>* cut) {
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const VertexId a = path[i], b = path[i + 1];
    bool found = false;
    for (uint32_t j = s.vertex_start[a]; j < s.vertex_start[a + 1] && !found; ++j) {
      const CornerId c = s.vertex_corners[j];
      if (face_patch[FaceOf(c)] != patch || s.corners[NextCorner(c)] != b) continue;
      const CornerId e = PrevCorner(c);  // the corner opposite edge a -> b
      const CornerId o = s.opposite[e];
      if (o == kInvalidId || face_patch[FaceOf(o)] != patch) continue;
      (*cut)[e] = (*cut)[o] = 1;
      found = true;
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace splinemesh
