// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/segmentation.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "bspline/metis_lock.h"

namespace splinemesh {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Vec3 {
  double x, y, z;
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  double dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
  Vec3 cross(const Vec3& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
  double norm() const { return std::sqrt(dot(*this)); }
};

class Geometry {
 public:
  Geometry(const Surface& s, const std::vector<float>& positions) : s_(s), pos_(positions) {}
  Vec3 P(VertexId v) const {
    const uint32_t w = s_.welded_of[TgVertex(v)].value();
    return {pos_[3 * w], pos_[3 * w + 1], pos_[3 * w + 2]};
  }
  Vec3 Normal(FaceId f) const {
    const Vec3 a = P(s_.corners[3 * f]), b = P(s_.corners[3 * f + 1]), c = P(s_.corners[3 * f + 2]);
    Vec3 n = (b - a).cross(c - a);
    const double l = n.norm();
    return l > 0 ? Vec3{n.x / l, n.y / l, n.z / l} : Vec3{0, 0, 0};
  }
  // |Gaussian curvature| per TG vertex: the angle deficit (2 pi inside, pi on
  // a boundary, minus the angles of its corners).
  std::vector<double> AbsGaussian() const {
    std::vector<double> k(s_.num_vertices, 0.0);
    for (VertexId v = 0; v < s_.num_vertices; ++v) {
      double sum = 0;
      bool boundary = false;
      for (uint32_t i = s_.vertex_start[v]; i < s_.vertex_start[v + 1]; ++i) {
        const CornerId c = s_.vertex_corners[i];
        const Vec3 p = P(v), a = P(s_.corners[NextCorner(c)]), b = P(s_.corners[PrevCorner(c)]);
        const Vec3 e1 = a - p, e2 = b - p;
        const double l = e1.norm() * e2.norm();
        if (l > 0) sum += std::acos(std::clamp(e1.dot(e2) / l, -1.0, 1.0));
        boundary |= s_.opposite[NextCorner(c)] == kInvalidId || s_.opposite[PrevCorner(c)] == kInvalidId;
      }
      if (s_.vertex_start[v] == s_.vertex_start[v + 1]) continue;
      k[v] = std::abs((boundary ? kPi : 2 * kPi) - sum);
    }
    return k;
  }

 private:
  const Surface& s_;
  const std::vector<float>& pos_;
};

// METIS k-way partition of a set of faces (the dual graph restricted to
// them). Returns a part per face of `faces`.
Result<std::vector<idx_t>> Partition(const Surface& s, const std::vector<FaceId>& faces,
                                     const std::vector<uint32_t>& face_patch, uint32_t patch,
                                     const std::vector<double>& face_gauss, const std::vector<double>& face_cost_w,
                                     idx_t nparts, bool curvature_constraint) {
  const idx_t n = idx_t(faces.size());
  std::vector<idx_t> part(faces.size(), 0);
  if (nparts <= 1 || n <= 1) return part;
  nparts = std::min<idx_t>(nparts, n);
  auto local = [&](FaceId f) -> idx_t {
    auto it = std::lower_bound(faces.begin(), faces.end(), f);
    return it != faces.end() && *it == f ? idx_t(it - faces.begin()) : -1;
  };
  std::vector<idx_t> xadj(faces.size() + 1, 0), adjncy, adjwgt;
  adjncy.reserve(faces.size() * 3);
  for (idx_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const CornerId c = 3 * faces[i] + k;
      const CornerId o = s.opposite[c];
      if (o == kInvalidId || face_patch[FaceOf(o)] != patch) continue;
      const idx_t j = local(FaceOf(o));
      if (j < 0) continue;
      adjncy.push_back(j);
      adjwgt.push_back(idx_t(face_cost_w[c]));
    }
    xadj[i + 1] = idx_t(adjncy.size());
  }
  idx_t ncon = curvature_constraint ? 2 : 1;
  std::vector<idx_t> vwgt(faces.size() * size_t(ncon));
  double mean_gauss = 0;
  for (FaceId f : faces) mean_gauss += face_gauss[f];
  mean_gauss = std::max(mean_gauss / double(n), 1e-12);
  for (idx_t i = 0; i < n; ++i) {
    if (curvature_constraint) {
      vwgt[2 * i] = 1 + idx_t(std::min(1000.0, 100.0 * face_gauss[faces[i]] / mean_gauss));
      vwgt[2 * i + 1] = 100;
    } else {
      vwgt[i] = 1;
    }
  }
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_CONTIG] = 1;  // the face sets given here are connected
  real_t ubvec[2] = {1.5f, 1.5f};
  idx_t objval = 0;
  idx_t nv = n;
  const int rc = PartGraphKwaySerialized(&nv, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, adjwgt.data(),
                                     &nparts, nullptr, ubvec, options, &objval, part.data());
  if (rc != METIS_OK) return Internal("METIS failed with code " + std::to_string(rc));
  return part;
}

// Connected components (across patch-internal edges) of a face set.
std::vector<std::vector<FaceId>> Components(const Surface& s, const std::vector<FaceId>& faces,
                                            const std::vector<uint32_t>& face_patch, uint32_t patch) {
  std::vector<std::vector<FaceId>> out;
  std::vector<uint8_t> seen(faces.size(), 0);
  auto local = [&](FaceId f) -> int64_t {
    auto it = std::lower_bound(faces.begin(), faces.end(), f);
    return it != faces.end() && *it == f ? int64_t(it - faces.begin()) : -1;
  };
  for (size_t i = 0; i < faces.size(); ++i) {
    if (seen[i]) continue;
    std::vector<FaceId> comp;
    std::deque<size_t> q = {i};
    seen[i] = 1;
    while (!q.empty()) {
      const size_t a = q.front();
      q.pop_front();
      comp.push_back(faces[a]);
      for (int k = 0; k < 3; ++k) {
        const CornerId o = s.opposite[3 * faces[a] + k];
        if (o == kInvalidId || face_patch[FaceOf(o)] != patch) continue;
        const int64_t j = local(FaceOf(o));
        if (j >= 0 && !seen[j]) {
          seen[j] = 1;
          q.push_back(size_t(j));
        }
      }
    }
    std::sort(comp.begin(), comp.end());
    out.push_back(std::move(comp));
  }
  return out;
}

// Shortest path (in edges inside the patch, not cut) from any vertex in
// `from` to any vertex in `to`; empty if none.
std::vector<VertexId> ShortestPath(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
                                   const std::vector<uint8_t>& cut, const std::vector<VertexId>& from,
                                   const std::vector<uint8_t>& is_target) {
  std::vector<uint32_t> prev(s.num_vertices, kInvalidId);
  std::vector<uint8_t> seen(s.num_vertices, 0);
  std::deque<VertexId> q;
  for (VertexId v : from) {
    if (!seen[v]) {
      seen[v] = 1;
      q.push_back(v);
    }
  }
  while (!q.empty()) {
    const VertexId a = q.front();
    q.pop_front();
    if (is_target[a]) {
      std::vector<VertexId> path;
      for (VertexId v = a; v != kInvalidId; v = prev[v]) path.push_back(v);
      std::reverse(path.begin(), path.end());
      return path;
    }
    for (uint32_t i = s.vertex_start[a]; i < s.vertex_start[a + 1]; ++i) {
      const CornerId c = s.vertex_corners[i];
      if (face_patch[FaceOf(c)] != patch) continue;
      // Edge a -> next(c) is the edge opposite prev(c); it must be inside
      // the patch and not cut.
      const CornerId e = PrevCorner(c);
      const CornerId o = s.opposite[e];
      if (o == kInvalidId || face_patch[FaceOf(o)] != patch || cut[e]) continue;
      const VertexId b = s.corners[NextCorner(c)];
      if (!seen[b]) {
        seen[b] = 1;
        prev[b] = a;
        q.push_back(b);
      }
    }
  }
  return {};
}

}  // namespace

Result<Segmentation> SegmentSurface(const Surface& s, const std::vector<float>& positions,
                                    const SegmentationOptions& options) {
  const uint32_t nf = s.num_faces();
  Segmentation seg;
  seg.face_patch.assign(nf, 0);
  seg.cut.assign(s.corners.size(), 0);
  if (nf == 0) return seg;
  Geometry g(s, positions);
  const std::vector<double> kv = g.AbsGaussian();
  std::vector<double> face_gauss(nf);
  for (FaceId f = 0; f < nf; ++f) {
    face_gauss[f] = kv[s.corners[3 * f]] + kv[s.corners[3 * f + 1]] + kv[s.corners[3 * f + 2]];
  }
  // Cut cost per corner (its opposite edge): 1 / |n1 x n2|, integer, capped.
  std::vector<double> cost(s.corners.size(), 1.0);
  for (CornerId c = 0; c < s.corners.size(); ++c) {
    const CornerId o = s.opposite[c];
    if (o == kInvalidId) continue;
    const double sine = g.Normal(FaceOf(c)).cross(g.Normal(FaceOf(o))).norm();
    cost[c] = std::clamp(std::round(1.0 / std::max(sine, 0.01)), 1.0, 100.0);
  }

  // Partition each connected component on its own (METIS keeps parts
  // contiguous only within a connected graph), with parts in proportion to
  // its faces.
  std::vector<FaceId> all(nf);
  for (FaceId f = 0; f < nf; ++f) all[f] = f;
  uint32_t num_parts = 0;
  for (const std::vector<FaceId>& comp : Components(s, all, seg.face_patch, 0)) {
    const idx_t parts = std::max<idx_t>(1, idx_t(std::llround(double(options.patches) * double(comp.size()) / nf)));
    SM_ASSIGN_OR_RETURN(std::vector<idx_t> part,
                        Partition(s, comp, seg.face_patch, 0, face_gauss, cost, parts, true));
    idx_t top = 0;
    for (size_t i = 0; i < comp.size(); ++i) {
      seg.face_patch[comp[i]] = num_parts + uint32_t(part[i]);
      top = std::max(top, part[i] + 1);
    }
    num_parts += uint32_t(top);
  }
  // face_patch now holds the parts; Components above used label 0 for all.
  // Smooth the borders: a face whose neighbours across at least two of its
  // edges share another part joins it. Shorter, straighter borders cost
  // fewer bits and make rounder patches.
  constexpr int kSmoothPasses = 4;
  for (int pass = 0; pass < kSmoothPasses; ++pass) {
    bool changed = false;
    for (FaceId f = 0; f < nf; ++f) {
      uint32_t nb[3];
      int n = 0;
      for (int k = 0; k < 3; ++k) {
        const CornerId o = s.opposite[3 * f + k];
        if (o != kInvalidId) nb[n++] = seg.face_patch[FaceOf(o)];
      }
      for (int a = 0; a < n; ++a) {
        int same = 0;
        for (int b = 0; b < n; ++b) same += nb[b] == nb[a];
        if (same >= 2 && nb[a] != seg.face_patch[f]) {
          seg.face_patch[f] = nb[a];
          changed = true;
          break;
        }
      }
    }
    if (!changed) break;
  }
  // Connected components, then bisect whatever has a handle or no boundary.
  std::vector<std::vector<FaceId>> work = FacesByPatch(seg.face_patch, num_parts);
  std::vector<std::vector<FaceId>> done;
  std::vector<uint32_t> label(nf, 0);
  const std::vector<uint8_t> no_cut(s.corners.size(), 0);
  uint32_t next_label = nf;  // temporary labels, above every METIS part
  while (!work.empty()) {
    std::vector<FaceId> faces = std::move(work.back());
    work.pop_back();
    if (faces.empty()) continue;
    // Label the set alone so that BuildPatchDisc and Components see it.
    const uint32_t tmp = next_label++;
    for (FaceId f : faces) seg.face_patch[f] = tmp;
    std::vector<std::vector<FaceId>> comps = Components(s, faces, seg.face_patch, tmp);
    if (comps.size() > 1) {
      for (auto& c : comps) work.push_back(std::move(c));
      continue;
    }
    const PatchDisc d = BuildPatchDisc(s, seg.face_patch, tmp, faces, no_cut);
    if (d.genus() > 0 || d.loops.empty()) {
      SM_ASSIGN_OR_RETURN(std::vector<idx_t> halves, Partition(s, faces, seg.face_patch, tmp, face_gauss, cost, 2, false));
      std::vector<FaceId> a, b;
      for (size_t i = 0; i < faces.size(); ++i) (halves[i] == 0 ? a : b).push_back(faces[i]);
      if (a.empty() || b.empty()) {
        // METIS declined (tiny patches): the first face alone, the rest.
        if (faces.size() < 2) return Internal("segmentation: a one-face patch is closed");
        a = {faces[0]};
        b.assign(faces.begin() + 1, faces.end());
      }
      work.push_back(std::move(a));
      work.push_back(std::move(b));
      continue;
    }
    done.push_back(std::move(faces));
  }
  // Final labels in order of each patch's first face.
  std::sort(done.begin(), done.end(), [](const auto& x, const auto& y) { return x[0] < y[0]; });
  seg.num_patches = uint32_t(done.size());
  for (uint32_t p = 0; p < seg.num_patches; ++p) {
    for (FaceId f : done[p]) seg.face_patch[f] = p;
  }

  // Join boundary loops, then open caps.
  seg.cut_paths.resize(seg.num_patches);
  for (uint32_t p = 0; p < seg.num_patches; ++p) {
    const std::vector<FaceId>& faces = done[p];
    for (;;) {
      const PatchDisc d = BuildPatchDisc(s, seg.face_patch, p, faces, seg.cut);
      if (d.loops.size() <= 1) break;
      std::vector<VertexId> from;
      for (uint32_t w : d.loops[0]) from.push_back(d.wedge_vertex[Wedge(w)].value());
      std::vector<uint8_t> in_first(s.num_vertices, 0), target(s.num_vertices, 0);
      for (VertexId v : from) in_first[v] = 1;
      for (size_t l = 1; l < d.loops.size(); ++l) {
        for (uint32_t w : d.loops[l]) target[d.wedge_vertex[Wedge(w)].value()] = !in_first[d.wedge_vertex[Wedge(w)].value()];
      }
      std::vector<VertexId> path = ShortestPath(s, seg.face_patch, p, seg.cut, from, target);
      if (path.size() < 2 || !CutPath(s, seg.face_patch, p, path, &seg.cut)) {
        return Internal("segmentation: cannot join the boundary loops of a patch");
      }
      seg.cut_paths[p].push_back(std::move(path));
    }
    if (options.cap_cut_curvature < 0) continue;
    const PatchDisc d = BuildPatchDisc(s, seg.face_patch, p, faces, seg.cut);
    std::vector<uint8_t> on_boundary(s.num_vertices, 0);
    std::vector<VertexId> boundary;
    for (uint32_t w : d.loops[0]) {
      on_boundary[d.wedge_vertex[Wedge(w)].value()] = 1;
      boundary.push_back(d.wedge_vertex[Wedge(w)].value());
    }
    double interior = 0, best = -1;
    VertexId apex = kInvalidId;
    for (TgVertex t : d.wedge_vertex) {
      const VertexId v = t.value();
      if (on_boundary[v]) continue;
      interior += kv[v];
      if (kv[v] > best) {
        best = kv[v];
        apex = v;
      }
    }
    if (apex == kInvalidId || interior <= options.cap_cut_curvature) continue;
    std::vector<uint8_t> target(s.num_vertices, 0);
    target[apex] = 1;
    std::vector<VertexId> path = ShortestPath(s, seg.face_patch, p, seg.cut, boundary, target);
    if (path.size() >= 2 && CutPath(s, seg.face_patch, p, path, &seg.cut)) seg.cut_paths[p].push_back(std::move(path));
  }
  return seg;
}

}  // namespace splinemesh
