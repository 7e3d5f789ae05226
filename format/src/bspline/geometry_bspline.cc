// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/geometry_bspline.h"

#include <algorithm>
#include <chrono>
#include <cfloat>
#include <cmath>
#include <memory>
#include <string>

#include "bspline/j2k.h"
#include "bspline/parameterization.h"
#include "bspline/patch_disc.h"
#include "bspline/segmentation.h"
#include "bspline/surface_fit.h"
#include "connectivity/surface.h"
#include "container/byte_io.h"
#include "core/parallel.h"
#include "entropy/range_coder.h"
#include "refine/refine.h"
#include "tg/geometry_tg.h"

namespace splinemesh {

namespace {

constexpr int kPrecision = 16;
// Automatic patch count and grid (EncodeOptions patches / grid 0).
constexpr uint32_t kAutoPatchesLarge = 50;
constexpr uint32_t kAutoVerticesPerPatch = 600;
constexpr int kAutoGridLarge = 24;
constexpr int kAutoGridSmall = 16;
constexpr int kGutter = 2;  // replicated samples around each patch's grid
constexpr uint32_t kMaxGrid = 64;
constexpr uint32_t kMaxLayers = 16;

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

struct LabelModels {
  static constexpr int kRanks = 4;
  BitModel rank[4][3][kRanks];  // [edge neighbours][distinct candidates - 1, capped][rank]
  BitModel is_new[2];
  UIntModel path_count, path_length;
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

// The bilinear surface through a grid's four corner control points, at
// grid point (i, j); `corners` holds 12 doubles: (0,0), (n-1,0), (0,n-1),
// (n-1,n-1).
void BilinearBase(const double* corners, uint32_t n, uint32_t i, uint32_t j, double out[3]) {
  const double s = n > 1 ? double(i) / double(n - 1) : 0.0, t = n > 1 ? double(j) / double(n - 1) : 0.0;
  for (int c = 0; c < 3; ++c) {
    out[c] = (1 - s) * (1 - t) * corners[c] + s * (1 - t) * corners[3 + c] + (1 - s) * t * corners[6 + c] +
             s * t * corners[9 + c];
  }
}

struct GridLayout {
  uint32_t n = 0, cell = 0, columns = 0, rows = 0;
  uint32_t width() const { return columns * cell; }
  uint32_t height() const { return rows * cell; }
};

GridLayout MakeLayout(uint32_t patches, uint32_t n) {
  GridLayout g;
  g.n = n;
  g.cell = n + 2 * kGutter;
  g.columns = std::max<uint32_t>(1, uint32_t(std::ceil(std::sqrt(double(patches)))));
  g.rows = std::max<uint32_t>(1, (patches + g.columns - 1) / g.columns);
  return g;
}

// Control grids (n * n * 3 quantized values per patch) into three planes.
std::vector<int32_t> ToImage(const GridLayout& g, const std::vector<std::vector<int32_t>>& grids) {
  const uint32_t W = g.width(), H = g.height();
  const size_t plane = size_t(W) * H;
  std::vector<int32_t> img(plane * 3, 1 << (kPrecision - 1));
  for (size_t p = 0; p < grids.size(); ++p) {
    const uint32_t x0 = uint32_t(p % g.columns) * g.cell, y0 = uint32_t(p / g.columns) * g.cell;
    for (uint32_t y = 0; y < g.cell; ++y) {
      for (uint32_t x = 0; x < g.cell; ++x) {
        const int i = std::clamp(int(x) - kGutter, 0, int(g.n) - 1);
        const int j = std::clamp(int(y) - kGutter, 0, int(g.n) - 1);
        for (int c = 0; c < 3; ++c) {
          img[c * plane + size_t(y0 + y) * W + x0 + x] = grids[p][3 * (size_t(j) * g.n + i) + c];
        }
      }
    }
  }
  return img;
}

std::vector<int32_t> FromImage(const GridLayout& g, const std::vector<int32_t>& img, uint32_t p) {
  const uint32_t W = g.width();
  const size_t plane = size_t(W) * g.height();
  std::vector<int32_t> grid(size_t(g.n) * g.n * 3);
  const uint32_t x0 = (p % g.columns) * g.cell + kGutter, y0 = (p / g.columns) * g.cell + kGutter;
  for (uint32_t j = 0; j < g.n; ++j) {
    for (uint32_t i = 0; i < g.n; ++i) {
      for (int c = 0; c < 3; ++c) grid[3 * (size_t(j) * g.n + i) + c] = img[c * plane + size_t(y0 + j) * W + x0 + i];
    }
  }
  return grid;
}

struct Box {
  float min[3] = {0, 0, 0};
  float range = 0;
  int bits = kPrecision;
  double Dequantize(int k, int32_t q) const {
    return double(min[k]) + double(q) * (range > 0 ? double(range) / double((1 << bits) - 1) : 0.0);
  }
  int32_t Quantize(int k, double v) const {
    if (range <= 0) return 0;
    const double t = std::floor((v - double(min[k])) * double((1 << bits) - 1) / double(range) + 0.5);
    return int32_t(std::clamp(t, 0.0, double((1 << bits) - 1)));
  }
};

// Corner control points, quantized to `bits` on their box: each value is
// coded as the difference to a prediction (the same coordinate of the
// patch's previous corner, or of the previous patch's first corner; 0 for
// the very first), zigzag-mapped, with one adaptive integer model per
// coordinate.
struct CornerModels {
  UIntModel delta[3];
};

int32_t CornerPrediction(const std::vector<std::vector<int32_t>>& q, uint32_t p, int k, int c) {
  if (k > 0) return q[p][size_t(3 * (k - 1) + c)];
  if (p > 0) return q[p - 1][size_t(c)];
  return 0;
}

uint32_t ZigZag(int32_t v) { return v >= 0 ? uint32_t(v) << 1 : (uint32_t(-(v + 1)) << 1) | 1; }
int32_t UnZigZag(uint32_t u) { return (u & 1) ? -int32_t(u >> 1) - 1 : int32_t(u >> 1); }

Box BoxOf(const std::vector<double>& values) {
  Box b;
  if (values.empty()) return b;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = values[k];
  for (size_t i = 0; i < values.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], values[i]);
    hi[i % 3] = std::max(hi[i % 3], values[i]);
  }
  double range = 0;
  for (int k = 0; k < 3; ++k) {
    b.min[k] = float(lo[k]);
    // The float min may round up; widen so that every value is inside.
    if (double(b.min[k]) > lo[k]) b.min[k] = std::nextafter(b.min[k], -FLT_MAX);
    range = std::max(range, hi[k] - double(b.min[k]));
  }
  b.range = float(range);
  if (double(b.range) < range) b.range = std::nextafter(b.range, FLT_MAX);
  return b;
}

// The split of the surface between patches and mode tg: whole connected
// components too small for a patch are coded with the tg geometry coder.
struct ComponentSplit {
  Surface full;                    // every surface face
  std::vector<uint32_t> component;  // per face of `full`
  uint32_t num_components = 0;
  std::vector<uint32_t> tg_components;  // increasing ids
  std::vector<uint8_t> tg_vertex;       // per welded vertex: in a tg component
};

void ApplyTgComponents(ComponentSplit* cs, uint32_t num_welded, Surface* patch_surface) {
  std::vector<uint8_t> is_tg(cs->num_components, 0);
  for (uint32_t c : cs->tg_components) is_tg[c] = 1;
  std::vector<uint8_t> keep(cs->full.num_faces(), 1);
  cs->tg_vertex.assign(num_welded, 0);
  for (FaceId f = 0; f < cs->full.num_faces(); ++f) {
    if (!is_tg[cs->component[f]]) continue;
    keep[f] = 0;
    for (int k = 0; k < 3; ++k) cs->tg_vertex[cs->full.welded_of[cs->full.corners[3 * f + k]]] = 1;
  }
  *patch_surface = cs->tg_components.empty() ? cs->full : SubSurface(cs->full, keep);
}

// What both sides derive from the patches section and connectivity.
struct Patches {
  Surface surface;
  uint32_t num_patches = 0;
  int degree = 2;
  uint32_t grid = 24;
  int stretch_steps = kStretchSteps;
  std::vector<uint32_t> face_patch;
  std::vector<uint8_t> cut;
  std::vector<uint8_t> covered;       // per welded vertex: some surface face uses it
  std::vector<uint32_t> loose;        // welded vertices no surface face uses
  ComponentSplit split;
};

std::vector<uint8_t> CoveredWelded(const Surface& s, uint32_t num_welded) {
  std::vector<uint8_t> covered(num_welded, 0);
  for (VertexId v : s.corners) covered[s.welded_of[v]] = 1;
  return covered;
}

// A patch's control points from its residual grid and decoded corners.
std::vector<double> Reconstruct(const std::vector<int32_t>& q, const std::vector<double>& corners, const Box& rbox,
                                uint32_t n) {
  std::vector<double> ctl(q.size());
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      double base[3];
      BilinearBase(corners.data(), n, i, j, base);
      for (int c = 0; c < 3; ++c) {
        const size_t at = 3 * (size_t(j) * n + i) + c;
        ctl[at] = base[c] + rbox.Dequantize(c, q[at]);
      }
    }
  }
  return ctl;
}

// Parameterizes every patch and evaluates the surfaces at its wedges into
// per-welded sums. `control` holds n * n * 3 doubles per patch. Patches run
// in parallel; the sums are added in patch order, so the result does not
// depend on the thread count.
Status Evaluate(const Patches& P, const std::vector<std::vector<FaceId>>& faces,
                const std::vector<std::vector<double>>& control, std::vector<double>* sum,
                std::vector<uint32_t>* count) {
  BSplineBasis basis{int(P.grid), P.degree};
  std::vector<std::vector<uint32_t>> welded(P.num_patches);
  std::vector<std::vector<double>> xyz(P.num_patches);
  SM_RETURN_IF_ERROR(ParallelFor(P.num_patches, 0, [&](uint32_t p) -> Status {
    const PatchDisc d = BuildPatchDisc(P.surface, P.face_patch, p, faces[p], P.cut);
    if (!d.is_disc()) return Corrupt("patches: patch " + std::to_string(p) + " is not a disc");
    std::vector<double> uv;
    SM_RETURN_IF_ERROR(Parameterize(d, P.stretch_steps, &uv));
    welded[p].resize(d.num_wedges());
    xyz[p].resize(size_t(d.num_wedges()) * 3);
    for (uint32_t w = 0; w < d.num_wedges(); ++w) {
      EvaluateSurface(basis, control[p].data(), uv[2 * w], uv[2 * w + 1], &xyz[p][3 * size_t(w)]);
      welded[p][w] = P.surface.welded_of[d.wedge_vertex[w]];
    }
    return Status::Ok();
  }));
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    for (size_t w = 0; w < welded[p].size(); ++w) {
      for (int k = 0; k < 3; ++k) (*sum)[3 * size_t(welded[p][w]) + k] += xyz[p][3 * w + k];
      ++(*count)[welded[p][w]];
    }
  }
  return Status::Ok();
}

}  // namespace

// Everything about the surfaces that does not depend on the rate.
struct BsplineAnalysis {
  Patches P;
  std::vector<std::vector<FaceId>> faces;          // per patch
  std::vector<std::vector<double>> uv;             // per patch: (u, v) of every wedge
  std::vector<std::vector<uint32_t>> wedge_welded; // per patch: welded vertex of every wedge
  std::vector<uint8_t> patches;                    // patches section payload
  std::vector<std::vector<double>> corner_d;       // per patch: decoded corner control points
  std::vector<uint8_t> corner_coded;
  Box box, rbox;
  GridLayout g;
  std::vector<int32_t> image;                      // residual image, 16-bit samples
  std::vector<float> base_positions;               // welded; loose and tg vertices as decoded
  std::vector<float> tg_positions;                 // welded; the tg components' vertices as decoded
  std::vector<uint32_t> coding_order;              // mode tg's vertex order (refinement layers)
  uint32_t num_welded = 0;
  BsplineStats stats;                              // without layers
};

Status AnalyzeBspline(const std::vector<float>& positions, const TgConnectivity& tg, const Layout& layout,
                      const EncodeOptions& options, std::shared_ptr<const BsplineAnalysis>* result) {
  auto A = std::make_shared<BsplineAnalysis>();
  if (options.corner_bits < 1 || options.corner_bits > kPrecision) {
    return InvalidArgument("corner_bits must be 1 to 16");
  }
  if (options.grid != 0 && (options.grid < options.degree + 1 || options.grid > int(kMaxGrid))) {
    return InvalidArgument("grid must be 0 (auto) or in degree + 1 .. " + std::to_string(kMaxGrid));
  }
  if (options.degree < 1 || options.degree > kMaxDegree) return InvalidArgument("degree must be in 1..5");
  if (options.stretch_steps < 0 || options.stretch_steps > 64) return InvalidArgument("stretch_steps must be in 0..64");
  if (options.layers < 1 || options.layers > int(kMaxLayers)) return InvalidArgument("layers must be in 1..16");
  const auto t0 = Clock::now();
  // The grid that decides which components are too small, before the
  // automatic grid is known: the smallest automatic one.
  const int split_grid = options.grid > 0 ? options.grid : std::max(kAutoGridSmall, options.degree + 1);
  Patches& P = A->P;
  {
    // Components with fewer welded vertices than a patch has control points
    // would cost more as a surface than as vertices: mode tg codes them.
    ComponentSplit& cs = P.split;
    cs.full = BuildSurface(tg, layout);
    cs.component = SurfaceComponents(cs.full, &cs.num_components);
    const uint64_t limit = options.tg_component_vertices >= 0 ? uint64_t(options.tg_component_vertices)
                                                              : uint64_t(split_grid) * uint64_t(split_grid);
    std::vector<std::vector<uint32_t>> welded(cs.num_components);
    for (FaceId f = 0; f < cs.full.num_faces(); ++f) {
      for (int k = 0; k < 3; ++k) welded[cs.component[f]].push_back(cs.full.welded_of[cs.full.corners[3 * f + k]]);
    }
    for (uint32_t c = 0; c < cs.num_components; ++c) {
      std::sort(welded[c].begin(), welded[c].end());
      const size_t count = size_t(std::unique(welded[c].begin(), welded[c].end()) - welded[c].begin());
      if (count < limit) cs.tg_components.push_back(c);
    }
    ApplyTgComponents(&cs, layout.num_welded, &P.surface);
  }
  // Automatic patch count and grid (options 0): the paper's 50 patches of
  // 24 x 24 from 30000 vertices up; below, one patch per 600 vertices with
  // 16 x 16 control points, so that the control points stay well below the
  // vertex count (measured on ../shared/meshes, see bench bspline).
  uint32_t patch_vertices = 0;
  {
    std::vector<uint8_t> seen(layout.num_welded, 0);
    for (VertexId v : P.surface.corners) {
      const uint32_t w = P.surface.welded_of[v];
      patch_vertices += seen[w] == 0;
      seen[w] = 1;
    }
  }
  const uint32_t auto_patches = std::clamp<uint32_t>(uint32_t((patch_vertices + kAutoVerticesPerPatch / 2) /
                                                              kAutoVerticesPerPatch),
                                                     1, kAutoPatchesLarge);
  const uint32_t patches = options.patches > 0 ? options.patches : auto_patches;
  const int grid = options.grid > 0 ? options.grid
                                    : std::max(options.degree + 1, patches >= kAutoPatchesLarge ? kAutoGridLarge
                                                                                                : kAutoGridSmall);
  P.degree = options.degree;
  P.grid = uint32_t(grid);
  P.stretch_steps = options.stretch_steps;
  SegmentationOptions so;
  so.patches = patches;
  so.cap_cut_curvature = options.cap_cut_curvature;
  SM_ASSIGN_OR_RETURN(Segmentation seg, SegmentSurface(P.surface, positions, so));
  P.num_patches = seg.num_patches;
  P.face_patch = seg.face_patch;
  P.cut = seg.cut;
  const auto t1 = Clock::now();

  // Fit each patch.
  A->faces = FacesByPatch(P.face_patch, P.num_patches);
  const std::vector<std::vector<FaceId>>& faces = A->faces;
  A->uv.resize(P.num_patches);
  A->wedge_welded.resize(P.num_patches);
  BSplineBasis basis{int(P.grid), P.degree};
  std::vector<std::vector<double>> control(P.num_patches);
  BsplineStats& st = A->stats;
  st.patches = P.num_patches;
  st.grid = P.grid;
  // Patches in parallel (each writes only its own entries).
  std::vector<double> patch_param_ms(P.num_patches, 0.0), patch_fit_ms(P.num_patches, 0.0);
  std::vector<uint32_t> boundary(P.num_patches, 0);
  std::vector<double> fit_max(P.num_patches, 0.0);
  SM_RETURN_IF_ERROR(ParallelFor(P.num_patches, 0, [&](uint32_t p) -> Status {
    const PatchDisc d = BuildPatchDisc(P.surface, P.face_patch, p, faces[p], P.cut);
    if (!d.is_disc()) return Internal("bspline: patch " + std::to_string(p) + " is not a disc after cutting");
    const auto a = Clock::now();
    std::vector<double> uv;
    SM_RETURN_IF_ERROR(Parameterize(d, P.stretch_steps, &uv));
    patch_param_ms[p] = Ms(a, Clock::now());
    std::vector<double> xyz(size_t(d.num_wedges()) * 3);
    for (uint32_t w = 0; w < d.num_wedges(); ++w) {
      const uint32_t welded = P.surface.welded_of[d.wedge_vertex[w]];
      for (int k = 0; k < 3; ++k) xyz[3 * w + k] = positions[3 * size_t(welded) + k];
    }
    const double smoothing = options.smoothing * double(d.num_wedges()) / double(P.grid * P.grid);
    const auto b = Clock::now();
    if (options.resampled_fit) {
      const int m = std::max(2 * int(P.grid), int(std::ceil(1.5 * std::sqrt(double(d.num_wedges())))));
      SM_RETURN_IF_ERROR(FitSurfaceResampled(basis, uv, xyz, d.corner_wedge, m, &control[p]));
    } else {
      SM_RETURN_IF_ERROR(FitSurface(basis, uv, xyz, smoothing, &control[p]));
    }
    patch_fit_ms[p] = Ms(b, Clock::now());
    // The fit's own error (control points unquantized) at the vertices.
    double worst2 = 0;
    for (uint32_t w = 0; w < d.num_wedges(); ++w) {
      double at[3];
      EvaluateSurface(basis, control[p].data(), uv[2 * w], uv[2 * w + 1], at);
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += (at[k] - xyz[3 * w + k]) * (at[k] - xyz[3 * w + k]);
      worst2 = std::max(worst2, d2);
    }
    fit_max[p] = std::sqrt(worst2);
    for (uint32_t w = 0; w < d.num_wedges(); ++w) A->wedge_welded[p].push_back(P.surface.welded_of[d.wedge_vertex[w]]);
    A->uv[p] = std::move(uv);
    boundary[p] = uint32_t(d.loops[0].size());
    return Status::Ok();
  }));
  double param_ms = 0, fit_ms = 0;  // summed over patches (CPU time, not wall time)
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    param_ms += patch_param_ms[p];
    fit_ms += patch_fit_ms[p];
    st.patch_faces.push_back(uint32_t(faces[p].size()));
    st.patch_boundary.push_back(boundary[p]);
    st.patch_fit_max_error.push_back(fit_max[p]);
  }
  for (const auto& paths : seg.cut_paths) {
    st.cut_paths += uint32_t(paths.size());
    for (const auto& path : paths) st.cut_edges += uint32_t(path.size() - 1);
  }
  const auto t2 = Clock::now();

  // ------------------------------------------------------------ patches section
  ByteWriter pw;
  pw.PutVarint(P.num_patches);
  pw.PutU8(uint8_t(P.degree));
  pw.PutVarint(P.grid);
  pw.PutU8(uint8_t(P.stretch_steps));
  P.covered = CoveredWelded(P.split.full, layout.num_welded);
  for (uint32_t w = 0; w < layout.num_welded; ++w) {
    if (!P.covered[w]) P.loose.push_back(w);
  }
  pw.PutVarint(P.loose.size());
  {
    // Loose vertices: 16-bit positions on their own box.
    std::vector<double> lp;
    for (uint32_t w : P.loose) {
      for (int k = 0; k < 3; ++k) lp.push_back(positions[3 * size_t(w) + k]);
    }
    const Box lb = BoxOf(lp);
    if (!P.loose.empty()) {
      for (int k = 0; k < 3; ++k) pw.PutF32(lb.min[k]);
      pw.PutF32(lb.range);
      for (size_t i = 0; i < lp.size(); ++i) pw.PutU16(uint16_t(lb.Quantize(int(i % 3), lp[i])));
    }
  }
  // Components coded in mode tg: their ids (gaps between increasing ids),
  // then a geometry_tg payload for their vertices.
  pw.PutVarint(P.split.tg_components.size());
  for (size_t i = 0; i < P.split.tg_components.size(); ++i) {
    pw.PutVarint(P.split.tg_components[i] - (i ? P.split.tg_components[i - 1] + 1 : 0));
  }
  if (!P.split.tg_components.empty()) {
    ByteWriter tw;
    SM_RETURN_IF_ERROR(EncodeGeometryTg(positions, options.position_bits, tg, layout, &tw, &A->tg_positions,
                                        &P.split.tg_vertex));
    pw.PutVarint(tw.size());
    pw.PutBytes(tw.bytes());
    for (uint32_t w = 0; w < layout.num_welded; ++w) st.tg_vertices += P.split.tg_vertex[w];
  }
  st.tg_components = uint32_t(P.split.tg_components.size());
  RangeEncoder enc;
  auto models = std::make_unique<LabelModels>();
  uint32_t used = 0;
  std::vector<uint32_t> cand;
  for (FaceId f = 0; f < P.surface.num_faces(); ++f) {
    const uint32_t label = P.face_patch[f];
    const int en = Candidates(P.surface, P.face_patch, f, &cand);
    const int distinct = std::min<int>(int(cand.size()), 3) - 1;
    bool coded = false;
    for (int r = 0; r < int(cand.size()) && r < LabelModels::kRanks; ++r) {
      const bool hit = cand[size_t(r)] == label;
      enc.EncodeBit(&models->rank[en][std::max(distinct, 0)][r], hit);
      if (hit) {
        coded = true;
        break;
      }
    }
    if (!coded) {
      if (used > 0) enc.EncodeBit(&models->is_new[cand.empty()], label == used);
      if (label == used) {
        ++used;
      } else if (label < used) {
        enc.EncodeUniform(label, used);
      } else {
        return Internal("bspline: patch labels not in order of first face");
      }
    }
  }
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    models->path_count.Encode(&enc, uint32_t(seg.cut_paths[p].size()));
    for (const auto& path : seg.cut_paths[p]) {
      models->path_length.Encode(&enc, uint32_t(path.size() - 2));
      enc.EncodeUniform(path[0], P.surface.num_vertices);
      for (size_t i = 1; i < path.size(); ++i) {
        const std::vector<VertexId> nbrs = PatchNeighbours(P.surface, P.face_patch, p, path[i - 1]);
        const auto it = std::lower_bound(nbrs.begin(), nbrs.end(), path[i]);
        if (it == nbrs.end() || *it != path[i]) return Internal("bspline: cut path leaves its patch");
        enc.EncodeUniform(uint32_t(it - nbrs.begin()), uint32_t(nbrs.size()));
      }
    }
  }
  pw.PutBytes(enc.Finish());
  A->patches = pw.Take();

  // ------------------------------------------------------------ control section
  // Each patch: its four corner control points (corner_bits on the box of
  // all control points, predictively coded), and the grid minus the bilinear
  // surface through the decoded corners, as a residual image (16 bits on the
  // residuals' box). The residual absorbs the corners' quantization error,
  // so coarse corners cost little precision.
  std::vector<double> all;
  for (const auto& c : control) all.insert(all.end(), c.begin(), c.end());
  A->box = BoxOf(all);
  Box& box = A->box;
  box.bits = options.corner_bits;
  const uint32_t n = P.grid;
  const uint32_t corner_index[4] = {0, n - 1, (n - 1) * n, n * n - 1};
  std::vector<std::vector<int32_t>> corner_q(P.num_patches);
  std::vector<std::vector<double>>& corner_d = A->corner_d;
  corner_d.resize(P.num_patches);
  std::vector<double> residuals;
  std::vector<std::vector<double>> residual(P.num_patches);
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    corner_q[p].resize(12);
    corner_d[p].resize(12);
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) {
        corner_q[p][3 * k + c] = box.Quantize(c, control[p][3 * corner_index[k] + c]);
        corner_d[p][3 * k + c] = box.Dequantize(c, corner_q[p][3 * k + c]);
      }
    }
    residual[p].resize(control[p].size());
    for (uint32_t j = 0; j < n; ++j) {
      for (uint32_t i = 0; i < n; ++i) {
        double base[3];
        BilinearBase(corner_d[p].data(), n, i, j, base);
        for (int c = 0; c < 3; ++c) residual[p][3 * (j * n + i) + c] = control[p][3 * (j * n + i) + c] - base[c];
      }
    }
    residuals.insert(residuals.end(), residual[p].begin(), residual[p].end());
  }
  std::vector<uint8_t>& corner_coded = A->corner_coded;
  {
    RangeEncoder ce;
    auto cm = std::make_unique<CornerModels>();
    for (uint32_t p = 0; p < P.num_patches; ++p) {
      for (int k = 0; k < 4; ++k) {
        for (int c = 0; c < 3; ++c) {
          cm->delta[c].Encode(&ce, ZigZag(corner_q[p][size_t(3 * k + c)] - CornerPrediction(corner_q, p, k, c)));
        }
      }
    }
    corner_coded = ce.Finish();
  }
  // The residual box is centred on zero so that zero sits on a sample.
  Box& rbox = A->rbox;
  {
    double mag = 0;
    for (double r : residuals) mag = std::max(mag, std::abs(r));
    rbox.range = float(2 * mag);
    if (double(rbox.range) < 2 * mag) rbox.range = std::nextafter(rbox.range, FLT_MAX);
    for (int k = 0; k < 3; ++k) rbox.min[k] = -rbox.range / 2;
  }
  std::vector<std::vector<int32_t>> grids(P.num_patches);
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    grids[p].resize(residual[p].size());
    for (size_t i = 0; i < residual[p].size(); ++i) grids[p][i] = rbox.Quantize(int(i % 3), residual[p][i]);
  }
  A->g = MakeLayout(P.num_patches, P.grid);
  A->image = ToImage(A->g, grids);
  // What the decoder has before any surface: the input positions, with the
  // loose vertices as their 16 bits give them and the tg components' as
  // the tg coder gives them.
  A->base_positions = positions;
  for (uint32_t w = 0; w < layout.num_welded; ++w) {
    if (!P.split.tg_vertex.empty() && P.split.tg_vertex[w]) {
      for (int k = 0; k < 3; ++k) A->base_positions[3 * size_t(w) + k] = A->tg_positions[3 * size_t(w) + k];
    }
  }
  if (!P.loose.empty()) {
    std::vector<double> lp;
    for (uint32_t w : P.loose) {
      for (int k = 0; k < 3; ++k) lp.push_back(positions[3 * size_t(w) + k]);
    }
    const Box lb = BoxOf(lp);
    for (size_t i = 0; i < P.loose.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        A->base_positions[3 * size_t(P.loose[i]) + k] = float(lb.Dequantize(k, lb.Quantize(k, lp[3 * i + k])));
      }
    }
  }
  A->num_welded = layout.num_welded;
  A->coding_order = GeometryCodingOrder(tg, layout);
  st.segment_ms = Ms(t0, t1);
  st.parameterize_ms = param_ms;
  st.fit_ms = fit_ms;
  st.patches_wall_ms = Ms(t1, t2);
  st.image_ms = Ms(t2, Clock::now());
  *result = std::move(A);
  return Status::Ok();
}

Status EncodeBsplineControl(const BsplineAnalysis& A, const EncodeOptions& options, size_t fixed_bytes,
                            uint32_t num_vertices, BsplineEncoding* out) {
  if (options.layers < 1 || options.layers > int(kMaxLayers)) return InvalidArgument("layers must be in 1..16");
  const auto t2 = Clock::now();
  const Patches& P = A.P;
  const GridLayout& g = A.g;
  const Box& box = A.box;
  const Box& rbox = A.rbox;
  const uint32_t n = P.grid;
  out->patches = A.patches;
  out->stats = A.stats;
  BsplineStats& st = out->stats;
  std::vector<uint32_t> targets = options.layer_bytes;
  uint64_t control_bytes = options.control_bytes;
  const uint64_t total = options.target_bytes > 0 ? options.target_bytes
                         : options.target_bpv > 0 ? uint64_t(std::llround(options.target_bpv * num_vertices / 8.0))
                                                  : 0;
  const bool refine = options.refine_step > 0 || options.refine_sparse > 0;
  if (total > 0 && refine) {
    return InvalidArgument("with refinement layers give control_bytes or layer_bytes, not a stream target");
  }
  if (total > 0) {
    // Everything but the codestream: the stream so far, the patches section,
    // the control header (with its layer table, bounded by 5 bytes a layer)
    // and two section headers.
    const uint64_t fixed = fixed_bytes + out->patches.size() + 34 + A.corner_coded.size() +
                           5ull * uint64_t(options.layers) + 12;
    if (total < fixed + 64) {
      return InvalidArgument("a " + std::to_string(total) + "-byte stream is too small for mode bspline here: " +
                             "connectivity and patches alone take " + std::to_string(fixed) +
                             " bytes; ask for at least " + std::to_string(fixed + 64));
    }
    control_bytes = total - fixed;
  }
  if (targets.empty()) {
    // Default: the last layer at `control_bytes` (or 4 bits per vertex),
    // each earlier layer half the next.
    const uint32_t last = control_bytes > 0 ? uint32_t(std::min<uint64_t>(control_bytes, 1u << 30))
                                            : std::max<uint32_t>(256, A.num_welded / 2);
    targets.resize(size_t(options.layers));
    for (int k = options.layers - 1; k >= 0; --k) {
      targets[size_t(k)] = std::max<uint32_t>(64, last >> (options.layers - 1 - k));
    }
  }
  if (targets.size() > kMaxLayers) return InvalidArgument("at most 16 layers");
  ImageShape shape{g.width(), g.height(), 3, kPrecision};
  J2kStream j2k;  // empty when there is no patch
  if (P.num_patches > 0) {
    SM_ASSIGN_OR_RETURN(j2k, EncodeJ2k(A.image, shape, targets, 5));
  }
  ByteWriter cw;
  cw.PutU8(0);  // flags
  cw.PutU8(kGutter);
  for (int k = 0; k < 3; ++k) cw.PutF32(box.min[k]);
  cw.PutF32(box.range);
  cw.PutF32(rbox.range);
  cw.PutU8(uint8_t(box.bits));
  cw.PutVarint(A.corner_coded.size());
  cw.PutBytes(A.corner_coded);
  cw.PutVarint(j2k.layer_end.size());
  for (uint32_t e : j2k.layer_end) cw.PutVarint(e);
  out->codestream_offset = cw.size();
  cw.PutBytes(j2k.bytes);
  out->control = cw.Take();
  out->layer_end = j2k.layer_end;
  st.layer_bytes = j2k.layer_end;
  const auto t3 = Clock::now();

  // What the decoder reconstructs at every layer count (the same
  // parameterization: it depends on the connectivity alone).
  out->decoded.clear();
  BSplineBasis basis{int(P.grid), P.degree};
  for (size_t k = 0; k < j2k.layer_end.size(); ++k) {
    SM_ASSIGN_OR_RETURN(std::vector<int32_t> img, DecodeJ2k(j2k.bytes.data(), j2k.layer_end[k], shape));
    std::vector<double> sum(size_t(A.num_welded) * 3, 0.0);
    std::vector<uint32_t> count(A.num_welded, 0);
    for (uint32_t p = 0; p < P.num_patches; ++p) {
      const std::vector<double> ctl = Reconstruct(FromImage(g, img, p), A.corner_d[p], rbox, n);
      for (size_t w = 0; w < A.wedge_welded[p].size(); ++w) {
        double x[3];
        EvaluateSurface(basis, ctl.data(), A.uv[p][2 * w], A.uv[p][2 * w + 1], x);
        const uint32_t welded = A.wedge_welded[p][w];
        for (int c = 0; c < 3; ++c) sum[3 * size_t(welded) + c] += x[c];
        ++count[welded];
      }
    }
    std::vector<float> pos(size_t(A.num_welded) * 3);
    for (uint32_t w = 0; w < A.num_welded; ++w) {
      for (int c = 0; c < 3; ++c) {
        pos[3 * size_t(w) + c] = count[w] ? float(sum[3 * size_t(w) + c] / count[w]) : A.base_positions[3 * size_t(w) + c];
      }
    }
    out->decoded.push_back(std::move(pos));
  }
  st.image_ms += Ms(t2, t3);
  st.verify_ms = Ms(t3, Clock::now());
  out->control_layers = out->decoded.size();
  return EncodeBsplineRefine(A, options, out);
}

Status EncodeBsplineRefine(const BsplineAnalysis& A, const EncodeOptions& options, BsplineEncoding* out) {
  out->decoded.resize(out->control_layers);
  out->refine.clear();
  out->refine_end.clear();
  BsplineStats& st = out->stats;
  st.refine_layers = 0;
  const Patches& P = A.P;
  if ((options.refine_step > 0 || options.refine_sparse > 0) && P.num_patches > 0) {
    std::vector<uint8_t> refinable(A.num_welded, 0);
    for (const auto& ww : A.wedge_welded) {
      for (uint32_t w : ww) refinable[w] = 1;
    }
    const RefineGeometry rg = BuildRefineGeometry(P.split.full, out->decoded.back(), refinable, A.coding_order);
    RefinePlan plan;
    plan.step = options.refine_step;
    plan.tangent_shift = options.refine_tangent_shift;
    plan.splits = options.refine_splits;
    plan.sparse_threshold = options.refine_sparse;
    RefineEncoding re;
    SM_RETURN_IF_ERROR(EncodeRefinement(rg, A.base_positions, out->decoded.back(), plan, &re));
    out->refine = std::move(re.section);
    out->refine_end = std::move(re.layer_end);
    for (auto& d : re.decoded) out->decoded.push_back(std::move(d));
    st.refine_layers = uint32_t(out->refine_end.size());
  }
  return Status::Ok();
}

Status EncodeGeometryBspline(const std::vector<float>& positions, const TgConnectivity& tg, const Layout& layout,
                             const EncodeOptions& options, size_t fixed_bytes, uint32_t num_vertices,
                             BsplineEncoding* out) {
  std::shared_ptr<const BsplineAnalysis> analysis;
  SM_RETURN_IF_ERROR(AnalyzeBspline(positions, tg, layout, options, &analysis));
  return EncodeBsplineControl(*analysis, options, fixed_bytes, num_vertices, out);
}

Status DecodeGeometryBspline(ByteReader* pr, ByteReader* cr, ByteReader* rr, bool truncated_last,
                             const TgConnectivity& tg, const Layout& layout, int layers,
                             std::vector<float>* positions) {
  const bool truncated = truncated_last && rr == nullptr;  // the control section was cut
  Patches P;
  ComponentSplit& cs = P.split;
  cs.full = BuildSurface(tg, layout);
  cs.component = SurfaceComponents(cs.full, &cs.num_components);
  uint64_t num_patches, grid, num_loose;
  uint8_t degree, steps;
  SM_RETURN_IF_ERROR(pr->GetCount(std::max<uint64_t>(cs.full.num_faces(), 1), &num_patches, "patch count"));
  SM_RETURN_IF_ERROR(pr->GetU8(&degree));
  SM_RETURN_IF_ERROR(pr->GetCount(kMaxGrid, &grid, "grid size"));
  SM_RETURN_IF_ERROR(pr->GetU8(&steps));
  if (degree < 1 || degree > kMaxDegree || grid < uint64_t(degree) + 1 || steps > 64) {
    return Corrupt("patches: bad B-spline parameters");
  }
  P.num_patches = uint32_t(num_patches);
  P.degree = degree;
  P.grid = uint32_t(grid);
  P.stretch_steps = steps;
  P.covered = CoveredWelded(cs.full, layout.num_welded);
  for (uint32_t w = 0; w < layout.num_welded; ++w) {
    if (!P.covered[w]) P.loose.push_back(w);
  }
  SM_RETURN_IF_ERROR(pr->GetCount(layout.num_welded, &num_loose, "loose vertex count"));
  if (num_loose != P.loose.size()) return Corrupt("patches: loose vertex count differs from the connectivity");
  std::vector<float> loose_pos;
  if (num_loose > 0) {
    Box lb;
    for (int k = 0; k < 3; ++k) SM_RETURN_IF_ERROR(pr->GetF32(&lb.min[k]));
    SM_RETURN_IF_ERROR(pr->GetF32(&lb.range));
    if (!std::isfinite(lb.range) || lb.range < 0) return Corrupt("patches: bad loose vertex box");
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(lb.min[k]) || !(std::abs(double(lb.min[k]) + double(lb.range)) <= double(FLT_MAX))) {
        return Corrupt("patches: bad loose vertex box");
      }
    }
    for (uint64_t i = 0; i < num_loose * 3; ++i) {
      uint16_t q = 0;
      SM_RETURN_IF_ERROR(pr->GetU16(&q));
      loose_pos.push_back(float(lb.Dequantize(int(i % 3), q)));
    }
  }
  uint64_t num_tg;
  SM_RETURN_IF_ERROR(pr->GetCount(cs.num_components, &num_tg, "tg component count"));
  for (uint64_t i = 0; i < num_tg; ++i) {
    uint64_t gap;
    SM_RETURN_IF_ERROR(pr->GetVarint(&gap));
    if (gap >= cs.num_components) return Corrupt("patches: tg component id out of range");
    const uint64_t id = gap + (i ? uint64_t(cs.tg_components.back()) + 1 : 0);
    if (id >= cs.num_components) return Corrupt("patches: tg component id out of range");
    cs.tg_components.push_back(uint32_t(id));
  }
  ApplyTgComponents(&cs, layout.num_welded, &P.surface);
  const uint32_t nf = P.surface.num_faces();
  if ((nf > 0) != (num_patches > 0)) return Corrupt("patches: patch count does not fit the faces");
  if (num_patches > std::max<uint64_t>(nf, 1)) return Corrupt("patches: more patches than faces");
  std::vector<float> tg_pos;
  if (num_tg > 0) {
    uint64_t tg_size;
    SM_RETURN_IF_ERROR(pr->GetCount(pr->remaining(), &tg_size, "tg component bytes"));
    const uint8_t* tg_bytes;
    SM_RETURN_IF_ERROR(pr->GetBytes(size_t(tg_size), &tg_bytes));
    ByteReader tr(tg_bytes, size_t(tg_size), "patches (tg components)");
    SM_RETURN_IF_ERROR(DecodeGeometryTg(&tr, tg, layout, &tg_pos, &cs.tg_vertex));
  }
  const uint8_t* bytes;
  const size_t payload = pr->remaining();
  SM_RETURN_IF_ERROR(pr->GetBytes(payload, &bytes));
  RangeDecoder dec(bytes, payload);
  auto models = std::make_unique<LabelModels>();
  P.face_patch.assign(nf, 0);
  uint32_t used = 0;
  std::vector<uint32_t> cand;
  for (FaceId f = 0; f < nf; ++f) {
    const int en = Candidates(P.surface, P.face_patch, f, &cand);
    const int distinct = std::min<int>(int(cand.size()), 3) - 1;
    bool done = false;
    uint32_t label = 0;
    for (int r = 0; r < int(cand.size()) && r < LabelModels::kRanks; ++r) {
      if (dec.DecodeBit(&models->rank[en][std::max(distinct, 0)][r])) {
        label = cand[size_t(r)];
        done = true;
        break;
      }
    }
    if (!done) {
      const bool is_new = used == 0 || dec.DecodeBit(&models->is_new[cand.empty()]);
      if (is_new) {
        if (used >= P.num_patches) return Corrupt("patches: more patches than declared");
        label = used++;
      } else {
        label = dec.DecodeUniform(used);
      }
    }
    P.face_patch[f] = label;
    if ((f & 1023) == 0) SM_RETURN_IF_ERROR(DecoderStatus(dec, "patches", false));
  }
  if (used != P.num_patches) return Corrupt("patches: fewer patches than declared");
  P.cut.assign(P.surface.corners.size(), 0);
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    const uint32_t paths = models->path_count.Decode(&dec);
    if (paths > nf) return Corrupt("patches: too many cut paths");
    for (uint32_t k = 0; k < paths; ++k) {
      const uint64_t length = uint64_t(models->path_length.Decode(&dec)) + 2;
      if (length > P.surface.num_vertices + 1) return Corrupt("patches: cut path too long");
      std::vector<VertexId> path = {dec.DecodeUniform(P.surface.num_vertices)};
      for (uint64_t i = 1; i < length; ++i) {
        const std::vector<VertexId> nbrs = PatchNeighbours(P.surface, P.face_patch, p, path.back());
        if (nbrs.empty()) return Corrupt("patches: cut path leaves its patch");
        path.push_back(nbrs[dec.DecodeUniform(uint32_t(nbrs.size()))]);
      }
      SM_RETURN_IF_ERROR(DecoderStatus(dec, "patches", false));
      if (!CutPath(P.surface, P.face_patch, p, path, &P.cut)) return Corrupt("patches: cut along a missing edge");
    }
  }
  SM_RETURN_IF_ERROR(DecoderStatus(dec, "patches", true));

  // ------------------------------------------------------------ control section
  uint8_t flags, gutter;
  SM_RETURN_IF_ERROR(cr->GetU8(&flags));
  SM_RETURN_IF_ERROR(cr->GetU8(&gutter));
  if (flags != 0 || gutter != kGutter) return Corrupt("control: unknown layout");
  Box box;
  for (int k = 0; k < 3; ++k) SM_RETURN_IF_ERROR(cr->GetF32(&box.min[k]));
  SM_RETURN_IF_ERROR(cr->GetF32(&box.range));
  if (!std::isfinite(box.range) || box.range < 0) return Corrupt("control: bad quantization box");
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(box.min[k]) || !(std::abs(double(box.min[k]) + double(box.range)) <= double(FLT_MAX))) {
      return Corrupt("control: bad quantization box");
    }
  }
  Box rbox;
  SM_RETURN_IF_ERROR(cr->GetF32(&rbox.range));
  if (!std::isfinite(rbox.range) || rbox.range < 0) return Corrupt("control: bad residual range");
  for (int k = 0; k < 3; ++k) rbox.min[k] = -rbox.range / 2;
  uint8_t corner_bits;
  SM_RETURN_IF_ERROR(cr->GetU8(&corner_bits));
  if (corner_bits < 1 || corner_bits > kPrecision) return Corrupt("control: bad corner precision");
  box.bits = corner_bits;
  uint64_t corner_size;
  SM_RETURN_IF_ERROR(cr->GetCount(cr->remaining(), &corner_size, "corner bytes"));
  const uint8_t* corner_bytes;
  SM_RETURN_IF_ERROR(cr->GetBytes(size_t(corner_size), &corner_bytes));
  std::vector<std::vector<double>> corners(P.num_patches, std::vector<double>(12));
  {
    RangeDecoder cd(corner_bytes, size_t(corner_size));
    auto cm = std::make_unique<CornerModels>();
    std::vector<std::vector<int32_t>> cq(P.num_patches, std::vector<int32_t>(12));
    const int64_t top = (int64_t(1) << corner_bits) - 1;
    for (uint32_t p = 0; p < P.num_patches && !cd.failed(); ++p) {
      for (int k = 0; k < 4; ++k) {
        for (int c = 0; c < 3; ++c) {
          const int64_t q = int64_t(CornerPrediction(cq, p, k, c)) + UnZigZag(cm->delta[c].Decode(&cd));
          if (q < 0 || q > top) return Corrupt("control: corner control point outside its box");
          cq[p][size_t(3 * k + c)] = int32_t(q);
          corners[p][size_t(3 * k + c)] = box.Dequantize(c, int32_t(q));
        }
      }
    }
    SM_RETURN_IF_ERROR(DecoderStatus(cd, "control corners", true));
  }
  uint64_t num_layers;
  SM_RETURN_IF_ERROR(cr->GetCount(kMaxLayers, &num_layers, "layer count"));
  if ((num_layers == 0) != (P.num_patches == 0)) return Corrupt("control: layer count does not fit the patches");
  std::vector<uint32_t> layer_end(num_layers);
  uint64_t prev = 0;
  for (auto& e : layer_end) {
    uint64_t v;
    SM_RETURN_IF_ERROR(cr->GetVarint(&v));
    if (v < prev || v > (uint64_t(1) << 31)) return Corrupt("control: bad layer table");
    e = uint32_t(v);
    prev = v;
  }
  int available = int(num_layers);
  if (num_layers == 0) {
    if (cr->remaining() != 0) return Corrupt("control: a codestream without patches");
  } else if (truncated) {
    while (available > 0 && layer_end[size_t(available) - 1] > cr->remaining()) --available;
    if (available == 0) return Truncated("control: the prefix holds no complete layer");
  } else if (layer_end.back() != cr->remaining()) {
    return Corrupt("control: codestream length differs from the layer table");
  }
  if (rr != nullptr && (P.num_patches == 0 || available != int(num_layers))) {
    return Corrupt("refine: refinement layers without every control layer");
  }
  const int use = layers <= 0 || layers > available ? available : layers;
  if (use == 0 && P.num_patches > 0) return Corrupt("control: no layer");
  // Refinement layers to decode: all with layers 0, else those beyond the
  // control layers.
  const int refine_layers = rr == nullptr ? 0 : layers <= 0 ? int(kMaxRefineLayers) : layers - int(num_layers);
  const uint8_t* codestream;
  SM_RETURN_IF_ERROR(cr->GetBytes(cr->remaining(), &codestream));

  std::vector<double> sum(size_t(layout.num_welded) * 3, 0.0);
  std::vector<uint32_t> count(layout.num_welded, 0);
  if (P.num_patches > 0) {
    const GridLayout g = MakeLayout(P.num_patches, P.grid);
    if (uint64_t(g.width()) * g.height() > (1u << 26)) return LimitExceeded("control: image too large");
    ImageShape shape{g.width(), g.height(), 3, kPrecision};
    SM_ASSIGN_OR_RETURN(std::vector<int32_t> img, DecodeJ2k(codestream, layer_end[size_t(use) - 1], shape));
    std::vector<std::vector<double>> ctl(P.num_patches);
    for (uint32_t p = 0; p < P.num_patches; ++p) ctl[p] = Reconstruct(FromImage(g, img, p), corners[p], rbox, P.grid);
    const std::vector<std::vector<FaceId>> faces = FacesByPatch(P.face_patch, P.num_patches);
    SM_RETURN_IF_ERROR(Evaluate(P, faces, ctl, &sum, &count));
  }
  positions->assign(size_t(layout.num_welded) * 3, 0.0f);
  for (uint32_t w = 0; w < layout.num_welded; ++w) {
    for (int c = 0; c < 3; ++c) {
      (*positions)[3 * size_t(w) + c] = count[w]                       ? float(sum[3 * size_t(w) + c] / count[w])
                                        : num_tg > 0 && cs.tg_vertex[w] ? tg_pos[3 * size_t(w) + c]
                                                                        : 0.0f;
    }
  }
  for (size_t i = 0; i < P.loose.size(); ++i) {
    for (int k = 0; k < 3; ++k) (*positions)[3 * size_t(P.loose[i]) + k] = loose_pos[3 * i + k];
  }
  // Control points far outside their box (only a damaged stream has them)
  // can take a surface past the binary32 range.
  for (float x : *positions) {
    if (!std::isfinite(x)) return Corrupt("control: a decoded position is not finite");
  }
  if (refine_layers > 0) {
    // DecodeRefinement checks the positions it writes.
    std::vector<uint8_t> refinable(layout.num_welded, 0);
    for (uint32_t w = 0; w < layout.num_welded; ++w) refinable[w] = count[w] > 0;
    const RefineGeometry rg = BuildRefineGeometry(cs.full, *positions, refinable, GeometryCodingOrder(tg, layout));
    SM_RETURN_IF_ERROR(DecodeRefinement(rg, rr, truncated_last, refine_layers, positions));
  }
  return Status::Ok();
}

}  // namespace splinemesh
