// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "connectivity/manifold.h"

#include <algorithm>
#include <cassert>
#include <numeric>
#include <utility>

#include "core/union_find.h"

namespace splinemesh {

WeldedFaces SetDegenerateApart(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& welded_of_input) {
  WeldedFaces out;
  out.faces.reserve(indices.size());
  for (uint32_t f = 0; f < indices.size() / 3; ++f) {
    const uint32_t a = welded_of_input[indices[3 * f]];
    const uint32_t b = welded_of_input[indices[3 * f + 1]];
    const uint32_t c = welded_of_input[indices[3 * f + 2]];
    if (a == b || b == c || a == c) {
      out.degenerate.push_back(f);
      continue;
    }
    out.faces.insert(out.faces.end(), {a, b, c});
    out.input_face.push_back(f);
  }
  return out;
}

ManifoldMesh CutToManifold(uint32_t num_vertices, const std::vector<VertexId>& faces) {
  (void)num_vertices;
  const uint32_t num_corners = uint32_t(faces.size());
  ManifoldMesh m;
  m.twin.assign(num_corners, kInvalidId);

  // Group half-edges by undirected edge; within an edge, pair the k-th
  // half-edge of one direction with the k-th of the other, in corner order.
  std::vector<std::pair<uint64_t, CornerId>> edges(num_corners);
  for (CornerId c = 0; c < num_corners; ++c) {
    const uint64_t a = faces[c], b = faces[NextCorner(c)];
    edges[c] = {(std::min(a, b) << 32) | std::max(a, b), c};
  }
  std::sort(edges.begin(), edges.end());
  std::vector<CornerId> forward, backward;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 2) {
      const CornerId h = edges[i].second, t = edges[i + 1].second;
      if (faces[h] != faces[t]) {  // opposite directions: the common manifold case
        m.twin[h] = t;
        m.twin[t] = h;
      }
    } else if (j - i > 2) {
      forward.clear();
      backward.clear();
      for (size_t k = i; k < j; ++k) {
        const CornerId c = edges[k].second;
        (faces[c] < faces[NextCorner(c)] ? forward : backward).push_back(c);
      }
      for (size_t k = 0; k < std::min(forward.size(), backward.size()); ++k) {
        m.twin[forward[k]] = backward[k];
        m.twin[backward[k]] = forward[k];
      }
    }
    i = j;
  }

  // One vertex copy per fan: corners around a vertex joined through paired
  // edges. Then no two copies may be joined by two distinct edges (the
  // Touma-Gotsman decoder infers closures from the active lists, which is
  // only sound on simple meshes): cut such edges, which splits the fans at
  // both ends, and close the slits that leaves; repeat until no pair of
  // copies has two edges. Cuts only split copies and closing a slit changes
  // none, so this terminates; on a clean mesh it is a single check.
  m.corners.resize(num_corners);
  std::vector<std::pair<uint64_t, CornerId>> keys;
  for (;;) {
    UnionFind fans(num_corners);
    for (CornerId h = 0; h < num_corners; ++h) {
      const CornerId t = m.twin[h];
      if (t == kInvalidId || t < h) continue;
      fans.Union(h, NextCorner(t));
      fans.Union(NextCorner(h), t);
    }
    std::vector<VertexId> copy_of_root(num_corners, kInvalidId);
    m.source.clear();
    for (CornerId c = 0; c < num_corners; ++c) {
      const uint32_t root = fans.Find(c);
      if (copy_of_root[root] == kInvalidId) {
        copy_of_root[root] = VertexId(m.source.size());
        m.source.push_back(faces[c]);
      }
      m.corners[c] = copy_of_root[root];
    }
    keys.clear();
    for (CornerId h = 0; h < num_corners; ++h) {
      if (m.twin[h] != kInvalidId && m.twin[h] < h) continue;  // one entry per edge
      const uint64_t a = m.corners[h], b = m.corners[NextCorner(h)];
      keys.emplace_back((std::min(a, b) << 32) | std::max(a, b), h);
    }
    std::sort(keys.begin(), keys.end());
    bool changed = false;
    auto unpair = [&](CornerId h) {
      const CornerId t = m.twin[h];
      if (t == kInvalidId) return false;
      m.twin[h] = m.twin[t] = kInvalidId;
      return true;
    };
    for (size_t i = 0; i < keys.size();) {
      size_t j = i;
      while (j < keys.size() && keys[j].first == keys[i].first) ++j;
      if (j - i > 1) {
        bool any_paired = false;
        for (size_t k = i; k < j; ++k) any_paired |= m.twin[keys[k].second] != kInvalidId;
        if (any_paired) {
          // Cut the paired edges: this splits the fans at both ends.
          for (size_t k = i; k < j; ++k) changed |= unpair(keys[k].second);
        } else if (j - i == 2) {
          // Two boundary half-edges between the same copies can only run in
          // opposite directions (a copy has one boundary edge out and one
          // in): a slit left by an earlier cut. Close it; the copies stay.
          const CornerId h = keys[i].second, t = keys[i + 1].second;
          m.twin[h] = t;
          m.twin[t] = h;
          changed = true;
        }
      }
      i = j;
    }
    if (!changed) break;
  }
  m.num_vertices = m.num_real_vertices = uint32_t(m.source.size());
  m.num_real_faces = num_corners / 3;
  m.source_face.resize(m.num_real_faces);
  std::iota(m.source_face.begin(), m.source_face.end(), 0u);
  return m;
}

uint32_t CloseBoundaries(ManifoldMesh* mesh) {
  ManifoldMesh& m = *mesh;
  const uint32_t num_corners = uint32_t(m.corners.size());
  // Each vertex copy has a single fan, so at most one boundary half-edge
  // leaves it and at most one arrives.
  std::vector<CornerId> boundary_in(m.num_vertices, kInvalidId);
  std::vector<CornerId> boundary_list;
  for (CornerId h = 0; h < num_corners; ++h) {
    if (m.twin[h] != kInvalidId) continue;
    boundary_list.push_back(h);
    const VertexId b = m.corners[NextCorner(h)];
    assert(boundary_in[b] == kInvalidId);
    boundary_in[b] = h;
  }
  if (boundary_list.empty()) return 0;

  // Dummy face for boundary half-edge h = (a -> b) is (b, a, d).
  std::vector<FaceId> dummy_face_of(num_corners, kInvalidId);
  const FaceId first_dummy_face = m.num_faces();
  for (size_t i = 0; i < boundary_list.size(); ++i) dummy_face_of[boundary_list[i]] = first_dummy_face + FaceId(i);
  m.corners.resize(num_corners + 3 * boundary_list.size());
  m.twin.resize(m.corners.size(), kInvalidId);

  uint32_t loops = 0;
  std::vector<bool> done(boundary_list.size(), false);
  for (size_t i = 0; i < boundary_list.size(); ++i) {
    if (done[i]) continue;
    const VertexId d = m.num_vertices++;
    ++loops;
    // Walk the loop: the boundary half-edge before h = (a -> b) ends at a.
    CornerId h = boundary_list[i];
    do {
      const FaceId fd = dummy_face_of[h];
      done[fd - first_dummy_face] = true;
      const VertexId a = m.corners[h], b = m.corners[NextCorner(h)];
      const CornerId base = 3 * fd;
      m.corners[base + 0] = b;
      m.corners[base + 1] = a;
      m.corners[base + 2] = d;
      m.twin[base + 0] = h;  // b -> a
      m.twin[h] = base + 0;
      const CornerId g = boundary_in[a];  // (x -> a)
      assert(g != kInvalidId);
      const CornerId gd = 3 * dummy_face_of[g];
      m.twin[base + 1] = gd + 2;  // (a -> d) with (d -> a)
      m.twin[gd + 2] = base + 1;
      h = g;
    } while (h != boundary_list[i]);
  }
  return loops;
}

}  // namespace splinemesh
