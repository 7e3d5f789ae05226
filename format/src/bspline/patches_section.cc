// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/patches_section.h"

#include <algorithm>
#include <memory>
#include <string>

#include "bspline/box.h"
#include "bspline/patch_disc.h"
#include "bspline/surface_fit.h"
#include "container/stream_format.h"
#include "entropy/coder_io.h"
#include "entropy/range_coder.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

static_assert(kPatchBoundariesMinor <= kBsplineStreamMinor, "every bspline stream codes its labels as boundaries");

namespace {

struct LabelModels {
  static constexpr int kRanks = 4;
  BitModel rank[4][3][kRanks];  // [edge neighbours][distinct candidates - 1, capped][rank]
  BitModel is_new[2];
  UIntModel path_count, path_length;
  BitModel on_border;  // 1.8: a cut path starts on its patch's border
};

// Candidate labels for face f: the labels of the faces before f around its
// three vertices, those across its edges counting three times, most
// frequent first (ties: smaller label). Returns the number of faces across
// its edges that come before it.
int Candidates(const Surface& s, const std::vector<uint32_t>& label, FaceId f, std::vector<uint32_t>* out) {
  std::vector<std::pair<uint32_t, uint32_t>> counts;  // (label, count)
  auto add = [&](uint32_t l, uint32_t w) {
    for (auto& c : counts) {
      if (c.first == l) {
        c.second += w;
        return;
      }
    }
    counts.emplace_back(l, w);
  };
  int edge_neighbours = 0;
  for (int k = 0; k < 3; ++k) {
    const CornerId o = s.opposite[3 * f + k];
    if (o != kInvalidId && FaceOf(o) < f) {
      add(label[FaceOf(o)], 3);
      ++edge_neighbours;
    }
    const VertexId v = s.corners[3 * f + k];
    for (uint32_t i = s.vertex_start[v]; i < s.vertex_start[v + 1]; ++i) {
      const FaceId g = FaceOf(s.vertex_corners[i]);
      if (g < f) add(label[g], 1);
    }
  }
  std::sort(counts.begin(), counts.end(), [](const auto& x, const auto& y) {
    return x.second != y.second ? x.second > y.second : x.first < y.first;
  });
  out->clear();
  for (const auto& c : counts) out->push_back(c.first);
  return edge_neighbours;
}

// The neighbours of vertex a through edges of patch faces, sorted.
std::vector<VertexId> PatchNeighbours(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t patch,
                                      VertexId a) {
  std::vector<VertexId> out;
  for (uint32_t i = s.vertex_start[a]; i < s.vertex_start[a + 1]; ++i) {
    const CornerId c = s.vertex_corners[i];
    if (face_patch[FaceOf(c)] != patch) continue;
    out.push_back(s.corners[NextCorner(c)]);
    out.push_back(s.corners[PrevCorner(c)]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The border of one patch (1.8), as a set of vertex ids with rank and
// select in O(log V) (a Fenwick tree over the ids): a vertex of the patch's
// faces is on it when an edge of one of its faces at the vertex has no face
// across, a face of another patch across, or is cut. Cutting edge a-b adds
// exactly a and b, so the border after some paths is the initial one plus
// their vertices, kept incrementally: a damaged stream with many short
// paths costs their length, not the patch's size each.
class PatchBorder {
 public:
  explicit PatchBorder(uint32_t num_vertices) : in_(num_vertices, 0), tree_(size_t(num_vertices) + 1, 0) {}
  // Starts patch p's border from its faces (no cut inside it yet).
  void Reset(const Surface& s, const std::vector<uint32_t>& face_patch, uint32_t p, const std::vector<FaceId>& faces) {
    for (VertexId v : members_) Toggle(v, -1);
    members_.clear();
    for (FaceId f : faces) {
      for (int k = 0; k < 3; ++k) {
        const CornerId c = 3 * f + k;
        for (CornerId x : {NextCorner(c), PrevCorner(c)}) {
          const CornerId o = s.opposite[x];
          if (o == kInvalidId || face_patch[FaceOf(o)] != p) {
            Add(s.corners[c]);
            break;
          }
        }
      }
    }
  }
  void Add(VertexId v) {
    if (in_[v]) return;
    members_.push_back(v);
    Toggle(v, +1);
  }
  uint32_t size() const { return uint32_t(members_.size()); }
  bool contains(VertexId v) const { return v < in_.size() && in_[v]; }
  // The members below v.
  uint32_t Rank(VertexId v) const {
    uint32_t r = 0;
    for (size_t i = v; i > 0; i -= i & (~i + 1)) r += tree_[i];
    return r;
  }
  // The member of rank k < size().
  VertexId Select(uint32_t k) const {
    size_t pos = 0;
    size_t step = 1;
    while (step * 2 < tree_.size()) step *= 2;
    for (; step > 0; step /= 2) {
      if (pos + step < tree_.size() && tree_[pos + step] <= k) {
        pos += step;
        k -= tree_[pos];
      }
    }
    return VertexId(pos);  // the 1-based position pos + 1 is vertex pos
  }

 private:
  void Toggle(VertexId v, int d) {
    in_[v] = d > 0;
    for (size_t i = size_t(v) + 1; i < tree_.size(); i += i & (~i + 1)) tree_[i] = uint32_t(int64_t(tree_[i]) + d);
  }
  std::vector<uint8_t> in_;
  std::vector<uint32_t> tree_;
  std::vector<VertexId> members_;
};

// A label coded without a prediction: the next unused one (new) or, after
// a bit with model `is_new` once some label is used, one of the `used`
// ones, uniform. Labels are numbered in order of first occurrence.
template <bool kEncode>
Status CodeUnrankedLabel(Io<kEncode>& io, BitModel* is_new, uint32_t label, uint32_t num_patches, uint32_t* used,
                         uint32_t* coded) {
  if (*used == 0 || io.Bit(is_new, label == *used)) {
    if (kEncode && label != *used) return Internal("bspline: patch labels not in order of first face");
    if (*used >= num_patches) return Corrupt("patches: more patches than declared");
    *coded = (*used)++;
  } else {
    if (kEncode && label > *used) return Internal("bspline: patch labels not in order of first face");
    *coded = io.Uniform(label, *used);
  }
  return Status::Ok();
}

// Version 1.7 and earlier: the patch label of every surface face, ranked
// among its decoded neighbours' labels, or new, or uniform among those seen.
// Encoding reads `face_patch`; decoding writes it.
template <bool kEncode>
Status CodeFaceLabels(Io<kEncode>& io, const Surface& s, uint32_t num_patches, std::vector<uint32_t>* face_patch) {
  const uint32_t nf = s.num_faces();
  auto models = std::make_unique<LabelModels>();
  if constexpr (!kEncode) face_patch->assign(nf, 0);
  uint32_t used = 0;
  std::vector<uint32_t> cand;
  for (FaceId f = 0; f < nf; ++f) {
    const uint32_t label = kEncode ? (*face_patch)[f] : 0;
    const int en = Candidates(s, *face_patch, f, &cand);
    const int distinct = std::max(std::min<int>(int(cand.size()), 3) - 1, 0);
    bool ranked = false;
    uint32_t coded = 0;
    for (int r = 0; r < int(cand.size()) && r < LabelModels::kRanks; ++r) {
      if (io.Bit(&models->rank[en][distinct][r], cand[size_t(r)] == label)) {
        coded = cand[size_t(r)];
        ranked = true;
        break;
      }
    }
    if (!ranked) {
      SM_RETURN_IF_ERROR(CodeUnrankedLabel(io, &models->is_new[cand.empty()], label, num_patches, &used, &coded));
    }
    if constexpr (!kEncode) (*face_patch)[f] = coded;
    if ((f & 1023) == 0) SM_RETURN_IF_ERROR(io.Check("patches", false));
  }
  if (used != num_patches) {
    return kEncode ? Internal("bspline: a patch without faces") : Corrupt("patches: fewer patches than declared");
  }
  return Status::Ok();
}

// Version 1.8: the patch boundaries as a graph on the surface's edges, walked
// depth first from each of its components' first vertex. At each vertex the
// new boundary edges (to vertices not visited yet) are coded by their count
// and their turn from the edge the walk came in on, in the vertex's fan
// order; boundaries run mostly straight, so a turn costs about 1.5 bits
// where a face label cost about 3.5 bits per boundary edge. The faces are
// then grouped into regions (connected without crossing a boundary), and
// each region gets a label: new, or one seen before (a patch in several
// pieces). Encoding reads `face_patch`; decoding writes it.
struct BoundaryModels {
  static constexpr uint32_t kMaxTreeFan = 17;  // fans up to this size code their turn - 1 with a bit tree
  BitModel more_components;
  UIntModel count[4];  // new boundary edges at a vertex, by the known ones (capped at 3)
  BitTreeModel<4> turn[kMaxTreeFan + 1];  // first new edge after the incoming one (turn - 1), by fan size
  UIntModel turn_far;                     // the same in larger fans
  UIntModel first;                        // first new edge at a component's first vertex
  UIntModel gap;                          // each further new edge after the one before
  BitModel is_new;
};

// The corner of v after c around v: across the edge from v to c's next
// vertex, or kInvalidId at an open end (or where the faces disagree).
CornerId Rotate(const Surface& s, VertexId v, CornerId c) {
  const CornerId o = s.opposite[PrevCorner(c)];
  if (o == kInvalidId) return kInvalidId;
  const CornerId r = PrevCorner(o);
  return s.corners[r] == v ? r : kInvalidId;
}

// The corners of `v` in fan order: each next corner is the one across the
// edge from v to the current corner's next vertex (Rotate). Open fans
// first, from their first corner, in increasing corner order; then any
// closed fan, from its lowest corner. `mark` is scratch, one per corner,
// left all zero.
void FanOrder(const Surface& s, VertexId v, std::vector<uint8_t>* mark, std::vector<CornerId>* fan) {
  fan->clear();
  const uint32_t b = s.vertex_start[v], e = s.vertex_start[v + 1];
  for (uint32_t i = b; i < e; ++i) {
    const CornerId r = Rotate(s, v, s.vertex_corners[i]);
    if (r != kInvalidId) (*mark)[r] |= 1;  // has a predecessor
  }
  auto walk = [&](CornerId c) {
    while (c != kInvalidId && !((*mark)[c] & 2)) {
      (*mark)[c] |= 2;
      fan->push_back(c);
      c = Rotate(s, v, c);
    }
  };
  for (uint32_t i = b; i < e; ++i) {
    const CornerId c = s.vertex_corners[i];
    if (!((*mark)[c] & 1)) walk(c);
  }
  for (uint32_t i = b; i < e; ++i) walk(s.vertex_corners[i]);
  for (uint32_t i = b; i < e; ++i) (*mark)[s.vertex_corners[i]] = 0;
}

template <bool kEncode>
Status CodeBoundaryLabels(Io<kEncode>& io, const Surface& s, uint32_t num_patches, std::vector<uint32_t>* face_patch) {
  const uint32_t nf = s.num_faces();
  const size_t nc = s.corners.size();
  auto models = std::make_unique<BoundaryModels>();
  // Per corner: the edge opposite it is a boundary (both of its corners
  // are set together); `truth` is the encoder's.
  std::vector<uint8_t> bnd(nc, 0), truth;
  if constexpr (kEncode) {
    truth.assign(nc, 0);
    for (CornerId c = 0; c < nc; ++c) {
      const CornerId o = s.opposite[c];
      truth[c] = o != kInvalidId && (*face_patch)[FaceOf(c)] != (*face_patch)[FaceOf(o)];
    }
  }
  std::vector<uint8_t> visited(s.num_vertices, 0), mark(nc, 0);
  std::vector<CornerId> fan, stack;
  std::vector<uint32_t> cands, offsets, chosen;
  uint64_t visits = 0;
  // Visits v, entered on the edge of corner `in` (the corner of v whose
  // previous corner is opposite that edge), or kInvalidId at a component's
  // first vertex; pushes v's new boundary edges (as the corner opposite
  // each, in v's faces).
  auto visit = [&](VertexId v, CornerId in) -> Status {
    visited[v] = 1;
    FanOrder(s, v, &mark, &fan);
    const uint32_t m = uint32_t(fan.size());
    uint32_t ref = 0, known = 0;
    cands.clear();
    for (uint32_t i = 0; i < m; ++i) {
      const CornerId c = fan[i];
      if (c == in) ref = i;
      const CornerId x = PrevCorner(c);
      if (s.opposite[x] == kInvalidId) continue;
      const VertexId w = s.corners[NextCorner(c)];
      if (bnd[x]) {
        ++known;
      } else if (!visited[w]) {
        cands.push_back(i);
      } else if (kEncode && truth[x]) {
        return Internal("bspline: a boundary edge to a visited vertex not known");
      }
    }
    // The candidates' offsets after `ref` in cyclic fan order.
    offsets.clear();
    for (uint32_t i : cands) offsets.push_back((i + m - ref) % m);
    std::sort(offsets.begin(), offsets.end());
    uint32_t n = 0;
    chosen.clear();
    if constexpr (kEncode) {
      for (uint32_t off : offsets) {
        if (truth[PrevCorner(fan[(ref + off) % m])]) chosen.push_back(off);
      }
      n = uint32_t(chosen.size());
    }
    n = io.UInt(&models->count[std::min<uint32_t>(known, 3)], n);
    if (n > offsets.size()) return Corrupt("patches: more boundary edges than a vertex has");
    uint32_t last = 0;
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t want = kEncode ? chosen[j] : 0;
      uint64_t off;  // on 64 bits: "UInt + constant" never wraps around
      if (j > 0) {
        off = uint64_t(last) + 1 + io.UInt(&models->gap, kEncode ? want - last - 1 : 0);
      } else if (in == kInvalidId) {
        off = io.UInt(&models->first, want);
      } else if (m <= BoundaryModels::kMaxTreeFan) {
        off = 1 + uint64_t(io.Tree(&models->turn[m], kEncode ? want - 1 : 0));
      } else {
        off = 1 + uint64_t(io.UInt(&models->turn_far, kEncode ? want - 1 : 0));
      }
      if (off >= m || !std::binary_search(offsets.begin(), offsets.end(), uint32_t(off))) {
        return Corrupt("patches: a boundary edge that is not a new edge of its vertex");
      }
      const CornerId x = PrevCorner(fan[(ref + off) % m]);
      bnd[x] = bnd[s.opposite[x]] = 1;
      stack.push_back(x);
      last = uint32_t(off);
    }
    if ((++visits & 1023) == 0) SM_RETURN_IF_ERROR(io.Check("patches", false));
    return Status::Ok();
  };
  VertexId next_start = 0;  // the encoder's: components start at their lowest vertex
  for (uint64_t component = 0;; ++component) {
    VertexId start = 0;
    if constexpr (kEncode) {
      while (next_start < s.num_vertices) {
        bool has = false;
        if (!visited[next_start]) {
          for (uint32_t i = s.vertex_start[next_start]; i < s.vertex_start[next_start + 1] && !has; ++i) {
            const CornerId c = s.vertex_corners[i];
            has = truth[PrevCorner(c)] || truth[NextCorner(c)];
          }
        }
        if (has) break;
        ++next_start;
      }
      start = next_start;
    }
    if (!io.Bit(&models->more_components, kEncode ? start < s.num_vertices : 0)) break;
    if (component >= s.num_vertices) return Corrupt("patches: more boundary components than vertices");
    start = io.Uniform(start, s.num_vertices);
    if (visited[start]) return Corrupt("patches: a boundary component starts at a visited vertex");
    SM_RETURN_IF_ERROR(visit(start, kInvalidId));
    while (!stack.empty()) {
      const CornerId x = stack.back();
      stack.pop_back();
      const CornerId in = NextCorner(s.opposite[x]);
      const VertexId w = s.corners[in];
      if (w != s.corners[PrevCorner(x)]) return Corrupt("patches: inconsistent edge orientation");
      if (!visited[w]) SM_RETURN_IF_ERROR(visit(w, in));
    }
    SM_RETURN_IF_ERROR(io.Check("patches", false));
  }
  if constexpr (kEncode) {
    for (CornerId c = 0; c < nc; ++c) {
      if (truth[c] != bnd[c]) return Internal("bspline: a patch boundary edge the walk does not reach");
    }
  }
  // Regions: faces connected without crossing a boundary, numbered in order
  // of their lowest face; each gets its label in that order.
  std::vector<uint32_t> region(nf, kInvalidId);
  std::vector<FaceId> faces;
  if constexpr (!kEncode) face_patch->assign(nf, 0);
  uint32_t used = 0;
  for (FaceId f0 = 0; f0 < nf; ++f0) {
    if (region[f0] != kInvalidId) continue;
    const uint32_t label = kEncode ? (*face_patch)[f0] : 0;
    uint32_t coded = 0;
    SM_RETURN_IF_ERROR(CodeUnrankedLabel(io, &models->is_new, label, num_patches, &used, &coded));
    region[f0] = f0;
    faces.assign(1, f0);
    while (!faces.empty()) {
      const FaceId f = faces.back();
      faces.pop_back();
      (*face_patch)[f] = coded;
      for (int k = 0; k < 3; ++k) {
        const CornerId o = s.opposite[3 * f + k];
        if (o == kInvalidId || bnd[o] || region[FaceOf(o)] != kInvalidId) continue;
        region[FaceOf(o)] = f0;
        faces.push_back(FaceOf(o));
      }
    }
    SM_RETURN_IF_ERROR(io.Check("patches", false));
  }
  if (used != num_patches) {
    return kEncode ? Internal("bspline: a patch without faces") : Corrupt("patches: fewer patches than declared");
  }
  for (CornerId c = 0; c < nc; ++c) {
    if (bnd[c] && (*face_patch)[FaceOf(c)] == (*face_patch)[FaceOf(s.opposite[c])]) {
      return Corrupt("patches: a boundary between faces of the same patch");
    }
  }
  return Status::Ok();
}

template <bool kEncode>
Status CodeLabels(Io<kEncode>& io, const Surface& s, uint32_t num_patches, int minor,
                  std::vector<uint32_t>* face_patch) {
  if (minor >= kPatchBoundariesMinor && s.num_faces() > 0) return CodeBoundaryLabels(io, s, num_patches, face_patch);
  return CodeFaceLabels(io, s, num_patches, face_patch);
}

// The range-coded part of the section, both directions: the patch labels
// (CodeLabels), then each patch's cut paths (count, length, first vertex
// uniform, from 1.8 among the patch's border vertices where it is one, each
// next vertex uniform among the patch neighbours of the previous one).
// Encoding reads `face_patch` and `paths`; decoding writes them and `cut`.
template <bool kEncode>
Status CodePatchLabels(Io<kEncode>& io, const Surface& s, uint32_t num_patches, int minor,
                       std::vector<uint32_t>* face_patch, std::vector<uint8_t>* cut, CutPaths* paths) {
  const uint32_t nf = s.num_faces();
  SM_RETURN_IF_ERROR(CodeLabels(io, s, num_patches, minor, face_patch));
  auto models = std::make_unique<LabelModels>();
  if constexpr (!kEncode) paths->assign(num_patches, {});
  // From 1.8 a path's first vertex is coded among its patch's border
  // vertices where it is one (it always is in the reference encoder's
  // paths, which start on a boundary loop): the cut so far is kept on both
  // sides.
  const bool border_starts = minor >= kPatchBoundariesMinor;
  std::vector<uint8_t> local_cut;
  std::vector<uint8_t>* cuts = kEncode ? &local_cut : cut;
  cuts->assign(s.corners.size(), 0);
  std::vector<std::vector<FaceId>> patch_faces;
  if (border_starts) {
    patch_faces.resize(num_patches);
    for (FaceId f = 0; f < nf; ++f) patch_faces[(*face_patch)[f]].push_back(f);
  }
  PatchBorder border(border_starts ? s.num_vertices : 0);
  for (uint32_t p = 0; p < num_patches; ++p) {
    if (border_starts) border.Reset(s, *face_patch, p, patch_faces[p]);
    std::vector<std::vector<VertexId>>& patch_paths = (*paths)[p];
    const uint32_t count = io.UInt(&models->path_count, uint32_t(patch_paths.size()));
    if (count > nf) return Corrupt("patches: too many cut paths");
    for (uint32_t k = 0; k < count; ++k) {
      if constexpr (!kEncode) patch_paths.emplace_back();
      std::vector<VertexId>& path = patch_paths[k];
      const uint64_t length = uint64_t(io.UInt(&models->path_length, kEncode ? uint32_t(path.size() - 2) : 0)) + 2;
      if (length > uint64_t(s.num_vertices) + 1) return Corrupt("patches: cut path too long");
      VertexId first = kEncode ? path[0] : 0;
      bool on_border = false;
      if (border_starts && border.size() > 0) {
        on_border = io.Bit(&models->on_border, kEncode && border.contains(first));
        if (on_border) first = border.Select(io.Uniform(kEncode ? border.Rank(first) : 0, border.size()));
      }
      if (!on_border) first = io.Uniform(first, s.num_vertices);
      if constexpr (!kEncode) path.push_back(first);
      for (uint64_t i = 1; i < length; ++i) {
        const std::vector<VertexId> nbrs = PatchNeighbours(s, *face_patch, p, path[i - 1]);
        uint32_t at = 0;
        if constexpr (kEncode) {
          const auto it = std::lower_bound(nbrs.begin(), nbrs.end(), path[i]);
          if (it == nbrs.end() || *it != path[i]) return Internal("bspline: cut path leaves its patch");
          at = uint32_t(it - nbrs.begin());
        } else if (nbrs.empty()) {
          return Corrupt("patches: cut path leaves its patch");
        }
        at = io.Uniform(at, uint32_t(nbrs.size()));
        if constexpr (!kEncode) path.push_back(nbrs[at]);
      }
      SM_RETURN_IF_ERROR(io.Check("patches", false));
      if (!CutPath(s, *face_patch, p, path, cuts)) {
        return kEncode ? Internal("bspline: cut along a missing edge") : Corrupt("patches: cut along a missing edge");
      }
      if (border_starts) {
        for (VertexId v : path) border.Add(v);
      }
    }
  }
  return io.Check("patches", true);
}

}  // namespace

Status EncodePatchLabels(const Surface& s, uint32_t num_patches, const std::vector<uint32_t>& face_patch, int minor,
                         std::vector<uint8_t>* out, const CutPaths* paths) {
  if (face_patch.size() != s.num_faces()) return InvalidArgument("patch labels: one label per face");
  for (uint32_t l : face_patch) {
    if (l >= num_patches) return InvalidArgument("patch labels: a label out of range");
  }
  CutPaths coded = paths != nullptr ? *paths : CutPaths(num_patches);
  if (coded.size() != num_patches) return InvalidArgument("patch labels: cut paths for every patch");
  for (const auto& patch_paths : coded) {
    for (const auto& path : patch_paths) {
      if (path.size() < 2) return InvalidArgument("patch labels: a cut path of fewer than 2 vertices");
    }
  }
  RangeEncoder enc;
  Io<true> io;
  io.e = &enc;
  std::vector<uint32_t> labels = face_patch;
  SM_RETURN_IF_ERROR(CodePatchLabels(io, s, num_patches, minor, &labels, nullptr, &coded));
  *out = enc.Finish();
  return Status::Ok();
}

Status DecodePatchLabels(const uint8_t* data, size_t size, const Surface& s, uint32_t num_patches, int minor,
                         std::vector<uint32_t>* face_patch, CutPaths* paths, std::vector<uint8_t>* cut) {
  RangeDecoder dec(data, size);
  Io<false> io;
  io.d = &dec;
  CutPaths local_paths;
  std::vector<uint8_t> local_cut;
  return CodePatchLabels(io, s, num_patches, minor, face_patch, cut != nullptr ? cut : &local_cut,
                         paths != nullptr ? paths : &local_paths);
}

void PatchesHeader::Write(ByteWriter* w) const {
  w->PutVarint(num_patches);
  w->PutU8(degree);
  w->PutVarint(grid);
  w->PutU8(stretch_steps);
}

Status PatchesHeader::Read(ByteReader* r, uint64_t max_patches) {
  uint64_t patches, g;
  SM_RETURN_IF_ERROR(r->GetCount(max_patches, &patches, "patch count"));
  SM_RETURN_IF_ERROR(r->GetU8(&degree));
  SM_RETURN_IF_ERROR(r->GetCount(kMaxGrid, &g, "grid size"));
  SM_RETURN_IF_ERROR(r->GetU8(&stretch_steps));
  if (degree < 1 || degree > kMaxDegree || g < uint64_t(degree) + 1 || stretch_steps > kMaxStretchSteps) {
    return Corrupt("patches: bad B-spline parameters");
  }
  num_patches = uint32_t(patches);
  grid = uint32_t(g);
  return Status::Ok();
}

ComponentSplit SplitComponents(const TgConnectivity& tg, const Layout& layout) {
  ComponentSplit cs;
  cs.full = BuildSurface(tg, layout);
  cs.component = SurfaceComponents(cs.full, &cs.num_components);
  return cs;
}

std::vector<uint32_t> LooseVertices(const Surface& full, uint32_t num_welded) {
  std::vector<uint8_t> covered(num_welded, 0);
  for (CornerId c = 0; c < full.corners.size(); ++c) covered[full.welded_at(c)] = 1;
  std::vector<uint32_t> loose;
  for (uint32_t w = 0; w < num_welded; ++w) {
    if (!covered[w]) loose.push_back(w);
  }
  return loose;
}

void ApplySplit(Patches* P, uint32_t num_welded) {
  ComponentSplit* cs = &P->split;
  std::vector<uint8_t> is_tg(cs->num_components, 0);
  for (uint32_t c : cs->tg_components) is_tg[c] = 1;
  std::vector<uint8_t> keep(cs->full.num_faces(), 1);
  cs->tg_vertex.assign(num_welded, 0);
  for (FaceId f = 0; f < cs->full.num_faces(); ++f) {
    if (!is_tg[cs->component[f]]) continue;
    keep[f] = 0;
    for (int k = 0; k < 3; ++k) cs->tg_vertex[cs->full.welded_at(3 * f + k)] = 1;
  }
  P->surface = cs->tg_components.empty() ? cs->full : SubSurface(cs->full, keep);
}

namespace {

std::vector<double> LoosePositions(const Patches& P, const std::vector<float>& positions) {
  std::vector<double> lp;
  for (uint32_t w : P.loose) {
    for (int k = 0; k < 3; ++k) lp.push_back(positions[3 * size_t(w) + k]);
  }
  return lp;
}

}  // namespace

std::vector<float> LooseAsDecoded(const Patches& P, const std::vector<float>& positions) {
  const std::vector<double> lp = LoosePositions(P, positions);
  const Box lb = BoxOf(lp);
  std::vector<float> out(lp.size());
  for (size_t i = 0; i < lp.size(); ++i) out[i] = float(lb.Dequantize(int(i % 3), lb.Quantize(int(i % 3), lp[i])));
  return out;
}

Status WritePatchesSection(const Patches& P, const CutPaths& paths, const std::vector<float>& positions,
                           const std::vector<uint8_t>& tg_payload, ByteWriter* w) {
  P.header().Write(w);
  w->PutVarint(P.loose.size());
  if (!P.loose.empty()) {
    // Loose vertices: 16-bit positions on their own box.
    const std::vector<double> lp = LoosePositions(P, positions);
    const Box lb = BoxOf(lp);
    for (int k = 0; k < 3; ++k) w->PutF32(lb.min[k]);
    w->PutF32(lb.range);
    for (size_t i = 0; i < lp.size(); ++i) w->PutU16(uint16_t(lb.Quantize(int(i % 3), lp[i])));
  }
  // Components coded in mode tg: their ids (gaps between increasing ids),
  // then a geometry_tg payload for their vertices.
  const std::vector<uint32_t>& ids = P.split.tg_components;
  w->PutVarint(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) w->PutVarint(ids[i] - (i ? ids[i - 1] + 1 : 0));
  if (!ids.empty()) {
    w->PutVarint(tg_payload.size());
    w->PutBytes(tg_payload);
  }
  std::vector<uint8_t> data;
  SM_RETURN_IF_ERROR(EncodePatchLabels(P.surface, P.num_patches, P.face_patch, kPatchBoundariesMinor, &data, &paths));
  w->PutBytes(data);
  return Status::Ok();
}

Status ReadPatchesSection(ByteReader* r, int minor, const TgConnectivity& tg, const Layout& layout, Patches* P,
                          std::vector<float>* fixed, PatchesInfo* info) {
  ComponentSplit& cs = P->split;
  cs = SplitComponents(tg, layout);
  PatchesHeader h;
  SM_RETURN_IF_ERROR(h.Read(r, std::max<uint64_t>(cs.full.num_faces(), 1)));
  P->num_patches = h.num_patches;
  P->degree = h.degree;
  P->grid = h.grid;
  P->stretch_steps = h.stretch_steps;
  fixed->assign(size_t(layout.num_welded) * 3, 0.0f);
  // The loose vertices follow from the connectivity; the section only
  // confirms their count.
  P->loose = LooseVertices(cs.full, layout.num_welded);
  uint64_t num_loose;
  SM_RETURN_IF_ERROR(r->GetCount(layout.num_welded, &num_loose, "loose vertex count"));
  if (num_loose != P->loose.size()) return Corrupt("patches: loose vertex count differs from the connectivity");
  if (num_loose > 0) {
    Box lb;
    for (int k = 0; k < 3; ++k) SM_RETURN_IF_ERROR(r->GetF32(&lb.min[k]));
    SM_RETURN_IF_ERROR(r->GetF32(&lb.range));
    if (!lb.Valid()) return Corrupt("patches: bad loose vertex box");
    for (uint64_t i = 0; i < num_loose * 3; ++i) {
      uint16_t q = 0;
      SM_RETURN_IF_ERROR(r->GetU16(&q));
      (*fixed)[3 * size_t(P->loose[i / 3]) + i % 3] = float(lb.Dequantize(int(i % 3), q));
    }
  }
  uint64_t num_tg;
  SM_RETURN_IF_ERROR(r->GetCount(cs.num_components, &num_tg, "tg component count"));
  for (uint64_t i = 0; i < num_tg; ++i) {
    uint64_t gap;
    SM_RETURN_IF_ERROR(r->GetVarint(&gap));
    if (gap >= cs.num_components) return Corrupt("patches: tg component id out of range");
    const uint64_t id = gap + (i ? uint64_t(cs.tg_components.back()) + 1 : 0);
    if (id >= cs.num_components) return Corrupt("patches: tg component id out of range");
    cs.tg_components.push_back(uint32_t(id));
  }
  ApplySplit(P, layout.num_welded);
  const uint32_t nf = P->surface.num_faces();
  if ((nf > 0) != (P->num_patches > 0)) return Corrupt("patches: patch count does not fit the faces");
  if (P->num_patches > std::max<uint32_t>(nf, 1)) return Corrupt("patches: more patches than faces");
  PatchesInfo local;
  if (info == nullptr) info = &local;
  *info = PatchesInfo();
  if (num_tg > 0) {
    uint64_t tg_size;
    SM_RETURN_IF_ERROR(r->GetCount(r->remaining(), &tg_size, "tg component bytes"));
    const uint8_t* tg_bytes;
    SM_RETURN_IF_ERROR(r->GetBytes(size_t(tg_size), &tg_bytes));
    ByteReader tr(tg_bytes, size_t(tg_size), "patches (tg components)");
    std::vector<float> tg_pos;
    SM_RETURN_IF_ERROR(DecodeGeometryTg(&tr, /*minor=*/0, tg, layout, &tg_pos, &cs.tg_vertex));
    for (uint32_t w = 0; w < layout.num_welded; ++w) {
      if (!cs.tg_vertex[w]) continue;
      ++info->tg_vertices;
      for (int k = 0; k < 3; ++k) (*fixed)[3 * size_t(w) + k] = tg_pos[3 * size_t(w) + k];
    }
  }
  const uint8_t* bytes;
  const size_t payload = r->remaining();
  SM_RETURN_IF_ERROR(r->GetBytes(payload, &bytes));
  CutPaths paths;
  SM_RETURN_IF_ERROR(
      DecodePatchLabels(bytes, payload, P->surface, P->num_patches, minor, &P->face_patch, &paths, &P->cut));
  for (const auto& patch_paths : paths) {
    info->cut_paths += uint32_t(patch_paths.size());
    for (const auto& path : patch_paths) info->cut_edges += uint32_t(path.size() - 1);
  }
  return Status::Ok();
}

}  // namespace splinemesh
