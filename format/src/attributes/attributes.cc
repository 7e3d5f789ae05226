// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "attributes/attributes.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "core/int_math.h"
#include "entropy/coder_io.h"
#include "entropy/range_coder.h"

namespace splinemesh {

const char* AttributeKindName(AttributeKind kind) {
  switch (kind) {
    case AttributeKind::kGeneric: return "generic";
    case AttributeKind::kNormal: return "normal";
    case AttributeKind::kTangent: return "tangent";
    case AttributeKind::kTexcoord: return "texcoord";
    case AttributeKind::kColor: return "color";
    case AttributeKind::kJoints: return "joints";
    case AttributeKind::kWeights: return "weights";
  }
  return "unknown";
}

const char* AttributePredictorName(uint8_t p) {
  if (p & kPredictCopiesFlag) {
    switch (AttributePredictor(p & ~kPredictCopiesFlag)) {
      case AttributePredictor::kDelta: return "copies, delta";
      case AttributePredictor::kParallelogram: return "copies, parallelogram";
      case AttributePredictor::kGeometric: return "copies, geometric";
      case AttributePredictor::kTexcoord: return "copies, texcoord";
      case AttributePredictor::kTangent: return "copies, tangent";
      case AttributePredictor::kTangentNormal: return "copies, tangent from normal";
      case AttributePredictor::kSurfaceNormal: return "copies, surface normal";
      case AttributePredictor::kParamTexcoord: return "copies, texcoord from (u, v)";
      default: return "unknown";
    }
  }
  switch (AttributePredictor(p)) {
    case AttributePredictor::kDelta: return "delta";
    case AttributePredictor::kParallelogram: return "parallelogram";
    case AttributePredictor::kGeometric: return "geometric";
    case AttributePredictor::kTexcoord: return "texcoord";
    case AttributePredictor::kTangent: return "tangent";
    case AttributePredictor::kTangentNormal: return "tangent from normal";
    case AttributePredictor::kSurfaceNormal: return "surface normal";
    case AttributePredictor::kParamTexcoord: return "texcoord from (u, v)";
    default: return "unknown";
  }
}

namespace {

// The tangent predictions (4 and 5), which read the texture coordinates `ref`.
bool IsTangentPredictor(uint8_t base) {
  return base == uint8_t(AttributePredictor::kTangent) || base == uint8_t(AttributePredictor::kTangentNormal);
}

// The predictions from mode bspline's surfaces and maps (6 and 7).
bool IsSurfacePredictor(uint8_t base) {
  return base == uint8_t(AttributePredictor::kSurfaceNormal) || base == uint8_t(AttributePredictor::kParamTexcoord);
}

}  // namespace

bool AttributeHeader::octahedral() const {
  return type == ComponentType::kFloat && bits > 0 &&
         ((kind == AttributeKind::kNormal && components == 3) || (kind == AttributeKind::kTangent && components == 4));
}

int AttributeHeader::symbols() const {
  if (!octahedral()) return components;
  return kind == AttributeKind::kNormal ? 2 : 3;
}

namespace {

constexpr uint8_t kMaxKind = uint8_t(AttributeKind::kWeights);
constexpr uint8_t kMaxType = uint8_t(ComponentType::kUint32);
constexpr int kMaxQuantBits = 24;
constexpr int kMinOctBits = 2, kMaxOctBits = 16;
constexpr int kMaxLength = 40;  // |residual| < 2^40
constexpr int kLengthContexts = 9;
constexpr int kMaxParallelograms = 8;

bool IsInteger(ComponentType t) { return t != ComponentType::kFloat; }

// The range of an integer component type.
void TypeRange(ComponentType t, int64_t* lo, int64_t* hi) {
  switch (t) {
    case ComponentType::kInt8: *lo = -128; *hi = 127; return;
    case ComponentType::kUint8: *lo = 0; *hi = 255; return;
    case ComponentType::kInt16: *lo = -32768; *hi = 32767; return;
    case ComponentType::kUint16: *lo = 0; *hi = 65535; return;
    case ComponentType::kUint32: *lo = 0; *hi = 4294967295ll; return;
    case ComponentType::kFloat: *lo = -(int64_t(1) << 31); *hi = (int64_t(1) << 31) - 1; return;  // ordered bits
  }
}

// Binary32 bit patterns as integers in the order of the values (-0 just
// below +0), so that near values are near integers.
int64_t OrderedFromFloat(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return (b >> 31) ? -int64_t(b & 0x7FFFFFFFu) - 1 : int64_t(b);
}
float FloatFromOrdered(int64_t s) {
  const uint32_t b = s >= 0 ? uint32_t(s) : 0x80000000u | uint32_t(-(s + 1));
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

// The octahedral grid: coordinates 0..M per axis, M = 2^bits - 2 (even, so
// that the centre, the poles and the equator are on the grid).
int64_t OctMax(int bits) { return (int64_t(1) << bits) - 2; }

double Sign(double v) { return v < 0 ? -1.0 : 1.0; }

// The octahedron's fold of the lower half onto the square's corners (its
// own inverse): (x, y) -> ((1 - |y|) sgn x, (1 - |x|) sgn y).
void OctFold(double* x, double* y) {
  const double fx = (1.0 - std::abs(*y)) * Sign(*x);
  const double fy = (1.0 - std::abs(*x)) * Sign(*y);
  *x = fx;
  *y = fy;
}

// Grid point -> unit vector (the spec's order of operations).
void OctDecode(int64_t s0, int64_t s1, int bits, double out[3]) {
  const double m = double(OctMax(bits));
  double x = double(2 * s0 - OctMax(bits)) / m;
  double y = double(2 * s1 - OctMax(bits)) / m;
  const double z = (1.0 - std::abs(x)) - std::abs(y);
  if (z < 0) OctFold(&x, &y);
  const double len = std::sqrt((x * x + y * y) + z * z);
  out[0] = x / len;
  out[1] = y / len;
  out[2] = z / len;
}

// The grid point nearest to a direction, by plain rounding (predictions;
// the encoder's OctEncode also searches the neighbours for the best angle).
void OctRound(const double n[3], int bits, int64_t* s0, int64_t* s1) {
  const double l1 = (std::abs(n[0]) + std::abs(n[1])) + std::abs(n[2]);
  double x = n[0] / l1, y = n[1] / l1;
  if (n[2] < 0) OctFold(&x, &y);
  const int64_t m = OctMax(bits);
  const double hm = double(m) * 0.5;
  *s0 = std::clamp<int64_t>(int64_t(std::floor((x + 1.0) * hm + 0.5)), 0, m);
  *s1 = std::clamp<int64_t>(int64_t(std::floor((y + 1.0) * hm + 0.5)), 0, m);
}

// Unit vector -> the grid point whose decoding is closest in angle: the
// rounded one (OctRound) or one of its neighbours.
void OctEncode(const double n_in[3], int bits, int64_t* s0, int64_t* s1) {
  double n[3] = {n_in[0], n_in[1], n_in[2]};
  const double l1 = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
  if (!(l1 > 0) || !std::isfinite(l1)) {
    n[0] = n[1] = 0;
    n[2] = 1;
  }
  const int64_t m = OctMax(bits);
  int64_t u, v;
  OctRound(n, bits, &u, &v);
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  double best = -2;
  for (int64_t du = -1; du <= 1; ++du) {
    for (int64_t dv = -1; dv <= 1; ++dv) {
      const int64_t a = u + du, b = v + dv;
      if (a < 0 || a > m || b < 0 || b > m) continue;
      double d[3];
      OctDecode(a, b, bits, d);
      const double c = (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / len;
      if (c > best) {
        best = c;
        *s0 = a;
        *s1 = b;
      }
    }
  }
}

// Symbols of one attribute: domain size (0: unbounded, residuals plain)
// and the values.
struct Symbols {
  int m = 0;                          // symbols per vertex
  int64_t domain[4] = {0, 0, 0, 0};   // per symbol; > 0: residuals wrap modulo this
  int64_t lo = 0, hi = 0;             // exact symbols: the values of the type
  std::vector<int64_t> s;
  const std::vector<float>* positions = nullptr;  // kGeometric: the decoded positions
  const std::vector<uint8_t>* later_copy = nullptr;
  int bits = 0;                                   // kGeometric: the grid's
  const std::vector<double>* texcoords = nullptr;  // kTangent(Normal): the decoded texture coordinates (2 per vertex)
  const std::vector<double>* normals = nullptr;    // kTangentNormal: the decoded normals (3 per vertex)
  const std::vector<double>* surface_normals = nullptr;  // kSurfaceNormal: AttributeGeometry's
  const std::vector<double>* corner_uv = nullptr;        // kParamTexcoord: AttributeGeometry's
};

// Connectivity the predictions walk: the faces around each vertex, and for
// meshes with a vertex of more than kShortList faces the sorted half-edges.
constexpr uint32_t kShortList = 64;

struct Adjacency {
  std::vector<uint32_t> start, faces;  // vertex -> incident faces (CSR, increasing face)
  std::vector<std::pair<uint64_t, uint32_t>> half_edges;  // (a << 32 | b, face), sorted; empty if not needed

  // The third vertex of a face other than `f` with edge (a, b), or -1: the
  // faces with the directed edge b -> a first (a consistently oriented
  // neighbour), then those with a -> b, each in increasing face order; the
  // first with a third vertex. From the shorter of the two vertices' face
  // lists (both hold every such face, in the same order) when it is short,
  // else from the half-edges, so that fans and books of faces stay fast.
  int64_t Across(const std::vector<uint32_t>& idx, uint32_t f, uint32_t a, uint32_t b,
                 uint32_t* face = nullptr) const {
    const uint32_t na = start[a + 1] - start[a], nb = start[b + 1] - start[b];
    const uint32_t v = na <= nb ? a : b;
    if (std::min(na, nb) <= kShortList || half_edges.empty()) {
      for (int pass = 0; pass < 2; ++pass) {
        const uint32_t from = pass == 0 ? b : a, to = pass == 0 ? a : b;
        for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
          const uint32_t g = faces[i];
          if (g == f) continue;
          const uint32_t* t = &idx[3 * size_t(g)];
          if (!((t[0] == from && t[1] == to) || (t[1] == from && t[2] == to) || (t[2] == from && t[0] == to))) {
            continue;
          }
          for (int k = 0; k < 3; ++k) {
            if (t[k] != a && t[k] != b) {
              if (face) *face = g;
              return t[k];
            }
          }
        }
      }
      return -1;
    }
    for (uint64_t key : {uint64_t(b) << 32 | a, uint64_t(a) << 32 | b}) {
      auto it = std::lower_bound(half_edges.begin(), half_edges.end(), std::make_pair(key, uint32_t(0)));
      for (; it != half_edges.end() && it->first == key; ++it) {
        if (it->second == f) continue;
        const uint32_t* t = &idx[3 * size_t(it->second)];
        for (int k = 0; k < 3; ++k) {
          if (t[k] != a && t[k] != b) {
            if (face) *face = it->second;
            return t[k];
          }
        }
      }
    }
    return -1;
  }
};

Adjacency BuildAdjacency(const std::vector<uint32_t>& idx, uint32_t nv) {
  Adjacency a;
  const uint32_t nf = uint32_t(idx.size() / 3);
  a.start.assign(size_t(nv) + 1, 0);
  for (uint32_t i : idx) ++a.start[i + 1];
  for (uint32_t v = 0; v < nv; ++v) a.start[v + 1] += a.start[v];
  a.faces.resize(idx.size());
  std::vector<uint32_t> fill(a.start.begin(), a.start.end() - 1);
  for (uint32_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = idx[3 * size_t(f) + k];
      // A face listed once per vertex, even when it repeats the vertex.
      if (fill[v] > a.start[v] && a.faces[fill[v] - 1] == f) continue;
      a.faces[fill[v]++] = f;
    }
  }
  // Close the gaps left by repeated vertices.
  std::vector<uint32_t> start(size_t(nv) + 1, 0);
  size_t out = 0;
  for (uint32_t v = 0; v < nv; ++v) {
    start[v] = uint32_t(out);
    for (uint32_t i = a.start[v]; i < fill[v]; ++i) a.faces[out++] = a.faces[i];
  }
  start[nv] = uint32_t(out);
  a.faces.resize(out);
  a.start = std::move(start);
  bool long_list = false;
  for (uint32_t v = 0; v < nv && !long_list; ++v) long_list = a.start[v + 1] - a.start[v] > kShortList;
  if (long_list) {
    a.half_edges.reserve(idx.size());
    for (uint32_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t p = idx[3 * size_t(f) + k], q = idx[3 * size_t(f) + (k + 1) % 3];
        a.half_edges.emplace_back(uint64_t(p) << 32 | q, f);
      }
    }
    std::sort(a.half_edges.begin(), a.half_edges.end());
  }
  return a;
}

int64_t Wrap(int64_t v, int64_t domain) {
  int64_t r = v % domain;
  return r < 0 ? r + domain : r;
}

// kGeometric: the normal of the decoded faces around v (the sum of their
// cross products, so weighted by area), on the grid; false when it has no
// direction.
bool PredictGeometric(const Adjacency& adj, const std::vector<uint32_t>& idx, const std::vector<float>& pos, int bits,
                      uint32_t v, int64_t* out) {
  double n[3] = {0, 0, 0};
  for (uint32_t i = adj.start[v]; i < adj.start[v + 1]; ++i) {
    const uint32_t* t = &idx[3 * size_t(adj.faces[i])];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      const double p0 = pos[3 * size_t(t[0]) + k];
      e1[k] = double(pos[3 * size_t(t[1]) + k]) - p0;
      e2[k] = double(pos[3 * size_t(t[2]) + k]) - p0;
    }
    n[0] += e1[1] * e2[2] - e1[2] * e2[1];
    n[1] += e1[2] * e2[0] - e1[0] * e2[2];
    n[2] += e1[0] * e2[1] - e1[1] * e2[0];
  }
  const double l1 = (std::abs(n[0]) + std::abs(n[1])) + std::abs(n[2]);
  if (!(l1 > 0) || !std::isfinite(l1)) return false;
  OctRound(n, bits, &out[0], &out[1]);
  return true;
}

// kTangent: the direction of increasing u over the faces around v (from
// positions and texture coordinates, each face weighted by the sign of its
// texture area), made orthogonal to the faces' normal, on the grid; the
// handedness from the direction of increasing v. False without a direction.
// kTangentNormal (sy.normals set): orthogonal to v's decoded normal
// instead, as MikkTSpace makes tangents (when that normal has a length).
bool PredictTangent(const Adjacency& adj, const std::vector<uint32_t>& idx, const Symbols& sy, uint32_t v,
                    int64_t* out) {
  const std::vector<float>& pos = *sy.positions;
  const std::vector<double>& uv = *sy.texcoords;
  double t[3] = {0, 0, 0}, b[3] = {0, 0, 0}, n[3] = {0, 0, 0};
  for (uint32_t i = adj.start[v]; i < adj.start[v + 1]; ++i) {
    const uint32_t* f = &idx[3 * size_t(adj.faces[i])];
    int c = 0;
    while (c < 3 && f[c] != v) ++c;
    const uint32_t pa = f[(c + 1) % 3], pb = f[(c + 2) % 3];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      const double p0 = pos[3 * size_t(v) + k];
      e1[k] = double(pos[3 * size_t(pa) + k]) - p0;
      e2[k] = double(pos[3 * size_t(pb) + k]) - p0;
    }
    const double du1 = uv[2 * size_t(pa)] - uv[2 * size_t(v)], dv1 = uv[2 * size_t(pa) + 1] - uv[2 * size_t(v) + 1];
    const double du2 = uv[2 * size_t(pb)] - uv[2 * size_t(v)], dv2 = uv[2 * size_t(pb) + 1] - uv[2 * size_t(v) + 1];
    const double r = du1 * dv2 - du2 * dv1;
    if (r != 0) {
      const double sign = r < 0 ? -1.0 : 1.0;
      for (int k = 0; k < 3; ++k) {
        t[k] += (e1[k] * dv2 - e2[k] * dv1) * sign;
        b[k] += (e2[k] * du1 - e1[k] * du2) * sign;
      }
    }
    n[0] += e1[1] * e2[2] - e1[2] * e2[1];
    n[1] += e1[2] * e2[0] - e1[0] * e2[2];
    n[2] += e1[0] * e2[1] - e1[1] * e2[0];
  }
  if (sy.normals != nullptr) {
    const double* vn = &(*sy.normals)[3 * size_t(v)];
    if ((vn[0] * vn[0] + vn[1] * vn[1]) + vn[2] * vn[2] > 0) {
      for (int k = 0; k < 3; ++k) n[k] = vn[k];
    }
  }
  const double nl = std::sqrt((n[0] * n[0] + n[1] * n[1]) + n[2] * n[2]);
  if (nl > 0 && std::isfinite(nl)) {
    for (double& x : n) x /= nl;
    const double d = (t[0] * n[0] + t[1] * n[1]) + t[2] * n[2];
    for (int k = 0; k < 3; ++k) t[k] -= d * n[k];
  }
  const double l1 = (std::abs(t[0]) + std::abs(t[1])) + std::abs(t[2]);
  if (!(l1 > 0) || !std::isfinite(l1)) return false;
  OctRound(t, sy.bits, &out[0], &out[1]);
  // Handedness: w < 0 when (n x t) points against the v direction.
  const double c[3] = {n[1] * t[2] - n[2] * t[1], n[2] * t[0] - n[0] * t[2], n[0] * t[1] - n[1] * t[0]};
  out[2] = ((c[0] * b[0] + c[1] * b[1]) + c[2] * b[2]) < 0 ? 1 : 0;
  return true;
}

// A unit vector from a sum of unit normals, or false when it has no length.
bool UnitOf(const double* n, double out[3]) {
  const double len = std::sqrt((n[0] * n[0] + n[1] * n[1]) + n[2] * n[2]);
  if (!(len > 0) || !std::isfinite(len)) return false;
  for (int k = 0; k < 3; ++k) out[k] = n[k] / len;
  return true;
}

// kSurfaceNormal: the surfaces' unit normal at v plus the mean, over the
// decoded corners of the faces around v that have a surface normal, of
// their decoded normal less their surface normal (how far the mesh's
// normals lean from the surfaces' there), on the grid. False when v has no
// surface normal.
bool PredictSurfaceNormal(const Adjacency& adj, const std::vector<uint32_t>& idx, const Symbols& sy, uint32_t v,
                          int64_t* out) {
  const std::vector<double>& sn = *sy.surface_normals;
  double n[3];
  if (!UnitOf(&sn[3 * size_t(v)], n)) return false;
  double sum[3] = {0, 0, 0};
  int count = 0;
  for (uint32_t i = adj.start[v]; i < adj.start[v + 1]; ++i) {
    const uint32_t* t = &idx[3 * size_t(adj.faces[i])];
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = t[k];
      double su[3], du[3];
      if (u >= v || !UnitOf(&sn[3 * size_t(u)], su)) continue;
      OctDecode(sy.s[size_t(u) * sy.m], sy.s[size_t(u) * sy.m + 1], sy.bits, du);
      for (int c = 0; c < 3; ++c) sum[c] += du[c] - su[c];
      ++count;
    }
  }
  if (count > 0) {
    for (int c = 0; c < 3; ++c) n[c] += sum[c] / count;
  }
  const double l1 = (std::abs(n[0]) + std::abs(n[1])) + std::abs(n[2]);
  if (!(l1 > 0) || !std::isfinite(l1)) return false;
  OctRound(n, sy.bits, &out[0], &out[1]);
  return true;
}

// The prediction of vertex v's symbols from vertices 0..v-1.
void Predict(const Adjacency& adj, const std::vector<uint32_t>& idx, const Symbols& sy, uint8_t predictor, uint32_t v,
             int64_t* out) {
  const int m = sy.m;
  if ((predictor & kPredictCopiesFlag) && (*sy.later_copy)[v]) {
    for (int j = 0; j < m; ++j) out[j] = sy.s[size_t(v - 1) * m + j];
    return;
  }
  predictor &= uint8_t(~kPredictCopiesFlag);
  if (predictor == uint8_t(AttributePredictor::kGeometric) && PredictGeometric(adj, idx, *sy.positions, sy.bits, v, out)) {
    return;
  }
  if (IsTangentPredictor(predictor) && PredictTangent(adj, idx, sy, v, out)) return;
  if (predictor == uint8_t(AttributePredictor::kSurfaceNormal) && PredictSurfaceNormal(adj, idx, sy, v, out)) return;
  int64_t latest = -1;
  int64_t sum[4] = {0, 0, 0, 0};
  int n = 0;
  for (uint32_t i = adj.start[v]; i < adj.start[v + 1]; ++i) {
    const uint32_t f = adj.faces[i];
    const uint32_t* t = &idx[3 * size_t(f)];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < v) latest = std::max<int64_t>(latest, t[k]);
    }
    if (predictor != uint8_t(AttributePredictor::kParallelogram) || n == kMaxParallelograms) continue;
    int c = 0;
    while (c < 3 && t[c] != v) ++c;
    const uint32_t a = t[(c + 1) % 3], b = t[(c + 2) % 3];
    if (a >= v || b >= v || a == b) continue;
    const int64_t o = adj.Across(idx, f, a, b);
    if (o < 0 || o >= int64_t(v)) continue;
    for (int j = 0; j < m; ++j) {
      sum[j] += (sy.s[size_t(a) * m + j] + sy.s[size_t(b) * m + j]) - sy.s[size_t(o) * m + j];
    }
    ++n;
  }
  if (n > 0) {
    for (int j = 0; j < m; ++j) {
      out[j] = RoundedMean(sum[j], n);
      if (sy.domain[j] > 0) out[j] = Wrap(out[j], sy.domain[j]);
    }
    return;
  }
  if (latest < 0 && v > 0) latest = v - 1;
  for (int j = 0; j < m; ++j) out[j] = latest >= 0 ? sy.s[size_t(latest) * m + j] : 0;
}

struct Models {
  BitTreeModel<6> length[4][kLengthContexts];
  BitModel sign[4];
  BitModel mantissa[4][kMaxLength + 1][4];
  BitModel orientation;  // kTexcoord: which side of the edge
};

// kSurfaceNormal's residuals: the octahedral square [0, M]^2 extended past
// its edges by the octahedron's own folds, (x, M + d) ~ (M - x, M - d),
// (x, -d) ~ (M - x, d), (M + d, y) ~ (M - d, M - y), (-d, y) ~ (d, M - y),
// so that a prediction that moves a little moves the decoded normal a
// little (residuals stay small across the square's edges). Brings (x, y) back into the square.
void OctReduce(int64_t m, int64_t* x, int64_t* y) {
  *x = Wrap(*x, 2 * m);
  *y = Wrap(*y, 2 * m);
  if (*x > m) {
    *x = 2 * m - *x;
    *y = m - *y;
  }
  if (*y < 0) {
    *x = m - *x;
    *y = -*y;
  } else if (*y > m) {
    *x = m - *x;
    *y = 2 * m - *y;
  }
}

// The encoder's side: the point that OctReduce takes to s (or to a grid
// point of the same direction) nearest to the prediction p, as a residual.
// The points that reduce to s are s + L and (M - s0, -s1) + L, L the
// lattice of (aM, bM) with a + b even.
void OctResidual(int64_t m, const int64_t s[2], const int64_t p[2], int64_t r[2]) {
  int64_t best = -1;
  const int64_t bases[2][2] = {{s[0], s[1]}, {m - s[0], -s[1]}};
  for (const auto& b : bases) {
    const int64_t a0 = FloorDiv(p[0] - b[0], m), b0 = FloorDiv(p[1] - b[1], m);
    for (int64_t a = a0 - 1; a <= a0 + 2; ++a) {
      for (int64_t c = b0 - 1; c <= b0 + 2; ++c) {
        if (((a + c) & 1) != 0) continue;
        const int64_t q0 = b[0] + a * m, q1 = b[1] + c * m;
        const int64_t cost = (q0 > p[0] ? q0 - p[0] : p[0] - q0) + (q1 > p[1] ? q1 - p[1] : p[1] - q1);
        if (best < 0 || cost < best) {
          best = cost;
          r[0] = q0 - p[0];
          r[1] = q1 - p[1];
        }
      }
    }
  }
}

// kTexcoord (mode tg, 2-component texture coordinates): the mapping of the
// first decoded triangle (v, a, b) around v, carried from positions to
// texture space. The foot of v on the edge (a, b) maps to the same ratio
// between the texture coordinates of a and b, and the distance from it to
// the perpendicular, scaled by the ratio of the edge lengths, on one side
// or the other (`cand[0]`, `cand[1]`). False when there is no such
// triangle or its edge has no length in positions.
bool PredictTexcoord(const Adjacency& adj, const std::vector<uint32_t>& idx, const Symbols& sy, uint32_t v,
                     int64_t cand[2][2]) {
  const std::vector<float>& pos = *sy.positions;
  for (uint32_t i = adj.start[v]; i < adj.start[v + 1]; ++i) {
    const uint32_t* t = &idx[3 * size_t(adj.faces[i])];
    int c = 0;
    while (c < 3 && t[c] != v) ++c;
    const uint32_t a = t[(c + 1) % 3], b = t[(c + 2) % 3];
    if (a >= v || b >= v || a == b) continue;
    double ab[3], av[3];
    for (int k = 0; k < 3; ++k) {
      const double pa = pos[3 * size_t(a) + k];
      ab[k] = double(pos[3 * size_t(b) + k]) - pa;
      av[k] = double(pos[3 * size_t(v) + k]) - pa;
    }
    const double ab2 = (ab[0] * ab[0] + ab[1] * ab[1]) + ab[2] * ab[2];
    if (!(ab2 > 0)) return false;
    const double dot = (ab[0] * av[0] + ab[1] * av[1]) + ab[2] * av[2];
    const double ratio = dot / ab2;
    double foot2 = 0;  // squared distance of v from the edge's line
    for (int k = 0; k < 3; ++k) {
      const double d = av[k] - ratio * ab[k];
      foot2 += d * d;
    }
    const double h = std::sqrt(foot2 / ab2);  // distance over edge length
    const double ua = double(sy.s[size_t(a) * 2]), va = double(sy.s[size_t(a) * 2 + 1]);
    const double du = double(sy.s[size_t(b) * 2]) - ua, dv = double(sy.s[size_t(b) * 2 + 1]) - va;
    const double xu = ua + ratio * du, xv = va + ratio * dv;
    for (int o = 0; o < 2; ++o) {
      const double sign = o == 0 ? 1.0 : -1.0;
      const double pu = xu - sign * h * dv, pv = xv + sign * h * du;
      cand[o][0] = int64_t(std::floor(pu + 0.5));
      cand[o][1] = int64_t(std::floor(pv + 0.5));
      for (int j = 0; j < 2; ++j) {
        if (sy.domain[j] > 0) cand[o][j] = std::clamp<int64_t>(cand[o][j], 0, sy.domain[j] - 1);
      }
    }
    return true;
  }
  return false;
}

// The (u, v) of vertex x in face f, or null.
const double* CornerUv(const std::vector<double>& cu, const std::vector<uint32_t>& idx, uint32_t f, uint32_t x) {
  if (6 * size_t(f) + 6 > cu.size()) return nullptr;
  for (int k = 0; k < 3; ++k) {
    if (idx[3 * size_t(f) + k] == x) {
      const double* q = &cu[6 * size_t(f) + 2 * k];
      return std::isfinite(q[0]) && std::isfinite(q[1]) ? q : nullptr;
    }
  }
  return nullptr;
}

// kParamTexcoord: the mean over the decoded parallelograms around v (v, a,
// b in face f, o across the edge a-b in face g, as kParallelogram takes
// them) of the affine map that takes the (u, v) of triangle (o, a, b) to
// its texture coordinates, at v's (u, v); a parallelogram counts only if
// all four corners have a (u, v) and a and b have the same one in f and g
// (the edge is inside a patch and not cut). False when none counts.
bool PredictParamTexcoord(const Adjacency& adj, const std::vector<uint32_t>& idx, const Symbols& sy, uint32_t v,
                        int64_t out[2]) {
  const std::vector<double>& cu = *sy.corner_uv;
  double sum[2] = {0, 0};
  int n = 0;
  for (uint32_t i = adj.start[v]; i < adj.start[v + 1] && n < kMaxParallelograms; ++i) {
    const uint32_t f = adj.faces[i];
    const uint32_t* t = &idx[3 * size_t(f)];
    int c = 0;
    while (c < 3 && t[c] != v) ++c;
    const uint32_t a = t[(c + 1) % 3], b = t[(c + 2) % 3];
    if (a >= v || b >= v || a == b) continue;
    uint32_t g = 0;
    const int64_t o = adj.Across(idx, f, a, b, &g);
    if (o < 0 || o >= int64_t(v)) continue;
    const double* qv = CornerUv(cu, idx, f, v);
    const double* qa = CornerUv(cu, idx, f, a);
    const double* qb = CornerUv(cu, idx, f, b);
    const double* ga = CornerUv(cu, idx, g, a);
    const double* gb = CornerUv(cu, idx, g, b);
    const double* qo = CornerUv(cu, idx, g, uint32_t(o));
    if (!qv || !qa || !qb || !ga || !gb || !qo) continue;
    if (qa[0] != ga[0] || qa[1] != ga[1] || qb[0] != gb[0] || qb[1] != gb[1]) continue;
    // The affine map of triangle (o, a, b) from (u, v) to texture space.
    const double e1[2] = {qa[0] - qo[0], qa[1] - qo[1]}, e2[2] = {qb[0] - qo[0], qb[1] - qo[1]};
    const double det = e1[0] * e2[1] - e1[1] * e2[0];
    if (!(std::abs(det) > 0) || !std::isfinite(det)) continue;
    const double d[2] = {qv[0] - qo[0], qv[1] - qo[1]};
    const double x = (d[0] * e2[1] - d[1] * e2[0]) / det, y = (e1[0] * d[1] - e1[1] * d[0]) / det;
    for (int j = 0; j < 2; ++j) {
      const double to = double(sy.s[size_t(o) * 2 + j]);
      const double ta = double(sy.s[size_t(a) * 2 + j]) - to, tb = double(sy.s[size_t(b) * 2 + j]) - to;
      sum[j] += to + x * ta + y * tb;
    }
    ++n;
  }
  if (n == 0) return false;
  for (int j = 0; j < 2; ++j) {
    const double pred = sum[j] / n;
    if (!std::isfinite(pred)) return false;
    const double hi = sy.domain[j] > 0 ? double(sy.domain[j] - 1) : 0.0;
    out[j] = int64_t(std::clamp(std::floor(pred + 0.5), 0.0, hi));
  }
  return true;
}

template <bool kEncode>
bool CodeResidual(Io<kEncode>& io, Models* md, int j, int ctx, int64_t* r) {
  const uint64_t mag = kEncode ? uint64_t(*r < 0 ? -*r : *r) : 0;
  int bl = 0;
  if constexpr (kEncode) {
    while (bl < 64 && (mag >> bl) != 0) ++bl;
  }
  const int len = int(io.Tree(&md->length[j][ctx], uint32_t(bl)));
  if (len == 0) {
    *r = 0;
    return true;
  }
  if (len > kMaxLength) return false;
  const int neg = io.Bit(&md->sign[j], *r < 0);
  uint64_t out = 1;
  int i = len - 2;
  uint32_t node = 1;
  for (int k = 0; k < 2 && i >= 0; ++k, --i) {
    const int bit = io.Bit(&md->mantissa[j][len][node], int((mag >> i) & 1));
    out = (out << 1) | uint64_t(bit);
    node = (node << 1) | uint32_t(bit);
  }
  // The rest equiprobable, at most 32 bits at a time.
  while (i >= 0) {
    const int n = std::min(i + 1, 32);
    const uint32_t chunk = uint32_t((mag >> (i + 1 - n)) & ((uint64_t(1) << n) - 1));
    out = (out << n) | io.Direct(chunk, n);
    i -= n;
  }
  *r = neg ? -int64_t(out) : int64_t(out);
  return true;
}

// One attribute's symbols, both directions: `sy->s` holds the symbols when
// encoding and receives them when decoding.
template <bool kEncode>
Status CodeSymbols(Io<kEncode>& io, const Adjacency& adj, const std::vector<uint32_t>& idx, uint32_t nv,
                   uint8_t predictor, Symbols* sy) {
  auto md = std::make_unique<Models>();
  const int m = sy->m;
  if constexpr (!kEncode) sy->s.assign(size_t(nv) * m, 0);
  int prev_len[4] = {0, 0, 0, 0};
  const uint8_t base = predictor & ~kPredictCopiesFlag;
  const bool param = base == uint8_t(AttributePredictor::kParamTexcoord);
  const bool texcoord = base == uint8_t(AttributePredictor::kTexcoord) || param;
  const bool folded = base == uint8_t(AttributePredictor::kSurfaceNormal);  // OctReduce on the first two
  const int64_t oct_max = folded ? OctMax(sy->bits) : 0;
  for (uint32_t v = 0; v < nv; ++v) {
    int64_t p[4];
    int64_t cand[2][2];
    const bool copy = (predictor & kPredictCopiesFlag) && (*sy->later_copy)[v];
    if (param && !copy && PredictParamTexcoord(adj, idx, *sy, v, p)) {
      // p set, no side to code.
    } else if (texcoord && !param && !copy && PredictTexcoord(adj, idx, *sy, v, cand)) {
      int o = 0;
      if constexpr (kEncode) {
        // The side whose residual is smaller.
        int64_t cost[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
          for (int j = 0; j < 2; ++j) {
            int64_t r = sy->s[size_t(v) * 2 + j] - cand[k][j];
            const int64_t d = sy->domain[j];
            if (d > 0) {
              r = Wrap(r, d);
              if (r >= (d + 1) / 2) r -= d;
            }
            cost[k] += r < 0 ? -r : r;
          }
        }
        o = cost[1] < cost[0] ? 1 : 0;
      }
      o = io.Bit(&md->orientation, o);
      p[0] = cand[o][0];
      p[1] = cand[o][1];
    } else {
      Predict(adj, idx, *sy, texcoord ? uint8_t((predictor & kPredictCopiesFlag) |
                                                uint8_t(AttributePredictor::kParallelogram))
                                      : predictor,
              v, p);
    }
    int64_t folded_r[2] = {0, 0};
    if constexpr (kEncode) {
      if (folded) OctResidual(oct_max, &sy->s[size_t(v) * m], p, folded_r);
    }
    for (int j = 0; j < m; ++j) {
      int64_t& s = sy->s[size_t(v) * m + j];
      int64_t r = 0;
      if (folded && j < 2) {
        r = folded_r[j];
      } else if constexpr (kEncode) {
        r = s - p[j];
        const int64_t d = sy->domain[j];
        if (d > 0) {
          r = Wrap(r, d);
          if (r >= (d + 1) / 2) r -= d;  // the nearest residual in the modulus
        }
      }
      if (!CodeResidual(io, md.get(), j, std::min(prev_len[j], kLengthContexts - 1), &r)) {
        return Corrupt("attributes: impossible residual length");
      }
      int bl = 0;
      for (uint64_t a = uint64_t(r < 0 ? -r : r); a != 0; a >>= 1) ++bl;
      prev_len[j] = bl;
      if (folded && j < 2) {
        folded_r[j] = r;
        if (j == 1) {
          // Both directions: the encoder's symbols become the reduced ones
          // (the same direction; a point on the square's edge has two).
          int64_t* sv = &sy->s[size_t(v) * m];
          sv[0] = p[0] + folded_r[0];
          sv[1] = p[1] + folded_r[1];
          OctReduce(oct_max, &sv[0], &sv[1]);
        }
        continue;
      }
      if constexpr (!kEncode) {
        s = sy->domain[j] > 0 ? Wrap(p[j] + r, sy->domain[j]) : p[j] + r;
        if (sy->domain[j] == 0 && (s < sy->lo || s > sy->hi)) {
          return Corrupt("attributes: a value outside its component type");
        }
      }
    }
    if ((v & 1023) == 1023) SM_RETURN_IF_ERROR(io.Check("attributes", false));
  }
  return Status::Ok();
}

// The box of a quantized attribute: binary32 minimum per component, one
// range, widened so that every value is inside.
void BoxOf(const MeshAttribute& a, uint32_t nv, AttributeHeader* h) {
  const int c = a.components;
  double lo[4], hi[4];
  for (int j = 0; j < c; ++j) lo[j] = hi[j] = nv > 0 ? a.values[j] : 0.0;
  for (uint32_t v = 0; v < nv; ++v) {
    for (int j = 0; j < c; ++j) {
      lo[j] = std::min(lo[j], a.values[size_t(v) * c + j]);
      hi[j] = std::max(hi[j], a.values[size_t(v) * c + j]);
    }
  }
  double range = 0;
  for (int j = 0; j < c; ++j) {
    h->min[j] = float(lo[j]);
    if (double(h->min[j]) > lo[j]) h->min[j] = std::nextafter(h->min[j], -FLT_MAX);
    range = std::max(range, hi[j] - double(h->min[j]));
  }
  h->range = float(range);
  if (double(h->range) < range) h->range = std::nextafter(h->range, FLT_MAX);
}

double Dequantize(const AttributeHeader& h, int j, int64_t s) {
  const double step = h.range > 0 ? double(h.range) / double((int64_t(1) << h.bits) - 1) : 0.0;
  return double(float(double(h.min[j]) + double(s) * step));
}

// Symbols -> values (what the decoder writes).
void ToValues(const AttributeHeader& h, const Symbols& sy, uint32_t nv, MeshAttribute* a) {
  a->kind = h.kind;
  a->type = h.type;
  a->normalized = h.normalized;
  a->components = h.components;
  a->bits = h.bits;
  const int c = h.components, m = sy.m;
  a->values.resize(size_t(nv) * c);
  for (uint32_t v = 0; v < nv; ++v) {
    const int64_t* s = &sy.s[size_t(v) * m];
    double* out = &a->values[size_t(v) * c];
    if (h.octahedral()) {
      double n[3];
      OctDecode(s[0], s[1], h.bits, n);
      for (int j = 0; j < 3; ++j) out[j] = double(float(n[j]));
      if (c == 4) out[3] = s[2] ? -1.0 : 1.0;
    } else if (h.quantized()) {
      for (int j = 0; j < c; ++j) out[j] = Dequantize(h, j, s[j]);
      if (h.unit_sum) {
        // The largest component (the first of equals) is 1 minus the others.
        int k = 0;
        for (int j = 1; j < c; ++j) {
          if (out[j] > out[k]) k = j;
        }
        double rest = 0;
        for (int j = 0; j < c; ++j) {
          if (j != k) rest += out[j];
        }
        out[k] = double(float(1.0 - rest));
      }
    } else if (h.type == ComponentType::kFloat) {
      for (int j = 0; j < c; ++j) out[j] = double(FloatFromOrdered(s[j]));
    } else {
      for (int j = 0; j < c; ++j) out[j] = double(s[j]);
    }
  }
}

// The moduli of an attribute's symbols: the octahedral grid's M + 1 and a
// tangent's sign 2, a quantized component 2^bits; exact values none.
void SetDomains(const AttributeHeader& h, Symbols* sy) {
  sy->m = h.symbols();
  sy->bits = h.bits;
  TypeRange(h.type, &sy->lo, &sy->hi);
  for (int j = 0; j < sy->m; ++j) {
    sy->domain[j] = h.octahedral() ? (j < 2 ? OctMax(h.bits) + 1 : 2) : h.quantized() ? int64_t(1) << h.bits : 0;
  }
}

// Whether predictor `p` (without the copies flag) may code attribute `h`:
// the geometric ones only octahedral normals, the texture ones only
// quantized 2-component texture coordinates, the tangent ones only
// octahedral tangents, each only with the geometry it reads (exact
// positions in mode tg; the surfaces in mode bspline).
bool PredictorApplies(const AttributeHeader& h, const AttributeGeometry& g, uint8_t p) {
  const bool positions = g.positions != nullptr;
  switch (AttributePredictor(p)) {
    case AttributePredictor::kGeometric: return positions && h.octahedral() && h.kind == AttributeKind::kNormal;
    case AttributePredictor::kTexcoord:
      return positions && h.quantized() && h.kind == AttributeKind::kTexcoord && h.components == 2;
    case AttributePredictor::kTangent:
    case AttributePredictor::kTangentNormal: return positions && h.octahedral() && h.kind == AttributeKind::kTangent;
    case AttributePredictor::kSurfaceNormal:
      return g.surface_normals != nullptr && h.octahedral() && h.kind == AttributeKind::kNormal;
    case AttributePredictor::kParamTexcoord:
      return g.corner_uv != nullptr && h.quantized() && h.kind == AttributeKind::kTexcoord && h.components == 2;
    default: return true;
  }
}

// Values -> symbols (encoder); checks them.
Status ToSymbols(const MeshAttribute& a, uint32_t nv, AttributeHeader* h, Symbols* sy) {
  const int c = a.components;
  sy->m = h->symbols();
  sy->s.assign(size_t(nv) * sy->m, 0);
  SetDomains(*h, sy);
  if (h->octahedral()) {
    for (uint32_t v = 0; v < nv; ++v) {
      const double* in = &a.values[size_t(v) * c];
      int64_t* s = &sy->s[size_t(v) * sy->m];
      OctEncode(in, h->bits, &s[0], &s[1]);
      if (c == 4) s[2] = in[3] < 0 ? 1 : 0;
    }
    return Status::Ok();
  }
  if (h->quantized()) {
    BoxOf(a, nv, h);
    const double scale = h->range > 0 ? double((int64_t(1) << h->bits) - 1) / double(h->range) : 0.0;
    for (size_t i = 0; i < a.values.size(); ++i) {
      const int j = int(i % size_t(c));
      const double t = std::floor((a.values[i] - double(h->min[j])) * scale + 0.5);
      sy->s[i] = int64_t(std::clamp(t, 0.0, double(sy->domain[j] - 1)));
    }
    return Status::Ok();
  }
  if (h->type == ComponentType::kFloat) {
    for (size_t i = 0; i < a.values.size(); ++i) sy->s[i] = OrderedFromFloat(float(a.values[i]));
    return Status::Ok();
  }
  for (size_t i = 0; i < a.values.size(); ++i) {
    const double x = a.values[i];
    if (!(x >= double(sy->lo) && x <= double(sy->hi)) || x != std::floor(x)) {
      return InvalidArgument("attribute " + std::string(AttributeKindName(a.kind)) + ": value " + std::to_string(x) +
                             " is not an integer of its component type");
    }
    sy->s[i] = int64_t(x);
  }
  return Status::Ok();
}

}  // namespace

void AttributesHeader::Write(ByteWriter* w) const {
  w->PutU8(0);  // flags
  w->PutVarint(attributes.size());
  for (const AttributeHeader& h : attributes) {
    w->PutU8(uint8_t(h.kind));
    w->PutU8(uint8_t(h.type));
    w->PutU8(uint8_t((h.normalized ? 1 : 0) | (h.unit_sum ? 2 : 0)));
    w->PutU8(uint8_t(h.components));
    w->PutU8(uint8_t(h.bits));
    w->PutU8(h.predictor);
    const uint8_t base = h.predictor & ~kPredictCopiesFlag;
    if (IsTangentPredictor(base)) w->PutU8(h.ref);
    if (base == uint8_t(AttributePredictor::kTangentNormal)) w->PutU8(h.normal_ref);
    if (h.quantized()) {
      for (int j = 0; j < h.components; ++j) w->PutF32(h.min[j]);
      w->PutF32(h.range);
    }
    w->PutVarint(h.size);
  }
}

namespace {

// The stream minor version a predictor needs.
int PredictorMinorVersion(uint8_t base) {
  if (base == uint8_t(AttributePredictor::kSurfaceNormal) || base == uint8_t(AttributePredictor::kParamTexcoord)) {
    return 5;
  }
  return base == uint8_t(AttributePredictor::kTangentNormal) ? 4 : 3;
}

}  // namespace

int AttributesHeader::MinorVersion() const {
  int minor = 3;
  for (const AttributeHeader& h : attributes) {
    minor = std::max(minor, PredictorMinorVersion(h.predictor & ~kPredictCopiesFlag));
  }
  return minor;
}

Status AttributesHeader::Read(ByteReader* r, int minor) {
  attributes.clear();
  uint8_t flags;
  SM_RETURN_IF_ERROR(r->GetU8(&flags));
  if (flags != 0) return Corrupt("attributes: unknown flags " + std::to_string(flags));
  uint64_t n;
  SM_RETURN_IF_ERROR(r->GetCount(kMaxAttributes, &n, "attribute count"));
  if (n == 0) return Corrupt("attributes: no attribute");
  for (uint64_t i = 0; i < n; ++i) {
    AttributeHeader h;
    uint8_t kind, type, norm, comps, bits;
    SM_RETURN_IF_ERROR(r->GetU8(&kind));
    SM_RETURN_IF_ERROR(r->GetU8(&type));
    SM_RETURN_IF_ERROR(r->GetU8(&norm));
    SM_RETURN_IF_ERROR(r->GetU8(&comps));
    SM_RETURN_IF_ERROR(r->GetU8(&bits));
    SM_RETURN_IF_ERROR(r->GetU8(&h.predictor));
    if (kind > kMaxKind) return Corrupt("attributes: unknown kind " + std::to_string(kind));
    if (type > kMaxType) return Corrupt("attributes: unknown component type " + std::to_string(type));
    if (norm > 3 || ((norm & 1) && type == uint8_t(ComponentType::kFloat))) return Corrupt("attributes: bad flags");
    if (comps < 1 || comps > 4) return Corrupt("attributes: " + std::to_string(comps) + " components");
    h.kind = AttributeKind(kind);
    h.type = ComponentType(type);
    h.normalized = (norm & 1) != 0;
    h.unit_sum = (norm & 2) != 0;
    h.components = comps;
    h.bits = bits;
    if (h.unit_sum && !(h.kind == AttributeKind::kWeights && h.quantized())) {
      return Corrupt("attributes: a unit sum on other than quantized weights");
    }
    if (IsInteger(h.type) && bits != 0) return Corrupt("attributes: quantization bits on an integer attribute");
    if (h.octahedral() ? (bits < kMinOctBits || bits > kMaxOctBits) : bits > kMaxQuantBits) {
      return Corrupt("attributes: bad quantization bits " + std::to_string(bits));
    }
    if ((h.predictor & ~kPredictCopiesFlag) >= uint8_t(AttributePredictor::kNumPredictors)) {
      return Corrupt("attributes: unknown predictor " + std::to_string(h.predictor));
    }
    const uint8_t base = h.predictor & ~kPredictCopiesFlag;
    if (PredictorMinorVersion(base) > minor) {
      return Corrupt(std::string("attributes: a ") + AttributePredictorName(base) + " prediction in a version 1." +
                     std::to_string(minor) + " stream");
    }
    if (IsTangentPredictor(base)) {
      SM_RETURN_IF_ERROR(r->GetU8(&h.ref));
      // An earlier 2-component texture coordinate attribute.
      if (h.ref >= attributes.size() || attributes[h.ref].kind != AttributeKind::kTexcoord ||
          attributes[h.ref].components != 2) {
        return Corrupt("attributes: a tangent prediction without its texture coordinates");
      }
    }
    if (base == uint8_t(AttributePredictor::kTangentNormal)) {
      SM_RETURN_IF_ERROR(r->GetU8(&h.normal_ref));
      // An earlier 3-component normal attribute.
      if (h.normal_ref >= attributes.size() || attributes[h.normal_ref].kind != AttributeKind::kNormal ||
          attributes[h.normal_ref].components != 3) {
        return Corrupt("attributes: a tangent-from-normal prediction without its normals");
      }
    }
    if (h.quantized()) {
      for (int j = 0; j < comps; ++j) {
        SM_RETURN_IF_ERROR(r->GetF32(&h.min[j]));
        if (!std::isfinite(h.min[j])) return Corrupt("attributes: bad box");
      }
      SM_RETURN_IF_ERROR(r->GetF32(&h.range));
      if (!std::isfinite(h.range) || h.range < 0) return Corrupt("attributes: bad box");
    }
    SM_RETURN_IF_ERROR(r->GetVarint(&h.size));
    if (h.size > (uint64_t(1) << 40)) return Corrupt("attributes: bad payload size");
    attributes.push_back(h);
  }
  return Status::Ok();
}

Status EncodeAttributes(const std::vector<uint32_t>& indices, const std::vector<uint8_t>& later_copy,
                        const AttributeGeometry& geometry, const std::vector<MeshAttribute>& attributes,
                        std::vector<uint8_t>* payload, std::vector<AttributeStats>* stats, int* minor,
                        std::vector<MeshAttribute>* decoded, const std::vector<int>& force) {
  const uint32_t num_vertices = uint32_t(later_copy.size());
  if (!later_copy.empty() && later_copy[0]) return InvalidArgument("attributes: vertex 0 cannot be a later copy");
  if (geometry.positions != nullptr && geometry.positions->size() != size_t(num_vertices) * 3) {
    return InvalidArgument("attributes: not one position per vertex");
  }
  if (geometry.surface_normals != nullptr && geometry.surface_normals->size() != size_t(num_vertices) * 3) {
    return InvalidArgument("attributes: not one surface normal per vertex");
  }
  if (geometry.corner_uv != nullptr && geometry.corner_uv->size() > indices.size() * 2) {
    return InvalidArgument("attributes: more corner parameters than corners");
  }
  if (attributes.empty()) return InvalidArgument("no attributes to code");
  if (attributes.size() > kMaxAttributes) {
    return InvalidArgument("at most " + std::to_string(kMaxAttributes) + " attributes per stream");
  }
  const Adjacency adj = BuildAdjacency(indices, num_vertices);
  AttributesHeader header;
  std::vector<std::vector<uint8_t>> payloads;
  stats->clear();
  std::vector<MeshAttribute> values;  // what the decoder gets, attribute by attribute
  const bool copies = std::find(later_copy.begin(), later_copy.end(), uint8_t(1)) != later_copy.end();
  for (const MeshAttribute& a : attributes) {
    const std::string name = AttributeKindName(a.kind);
    if (a.components < 1 || a.components > 4) return InvalidArgument("attribute " + name + ": 1 to 4 components");
    if (a.values.size() != size_t(num_vertices) * size_t(a.components)) {
      return InvalidArgument("attribute " + name + ": not one value per vertex");
    }
    if (a.normalized && a.type == ComponentType::kFloat) return InvalidArgument("attribute " + name + ": normalized float");
    AttributeHeader h;
    h.kind = a.kind;
    h.type = a.type;
    h.normalized = a.normalized;
    h.components = a.components;
    h.bits = IsInteger(a.type) ? 0 : a.bits;
    if (h.octahedral() ? (h.bits < kMinOctBits || h.bits > kMaxOctBits) : (h.bits < 0 || h.bits > kMaxQuantBits)) {
      return InvalidArgument("attribute " + name + ": quantization bits " + std::to_string(h.bits) + " out of range");
    }
    if (a.type == ComponentType::kFloat) {
      for (double x : a.values) {
        if (!std::isfinite(x)) return InvalidArgument("attribute " + name + ": a value is not finite");
      }
    }
    Symbols sy;
    SM_RETURN_IF_ERROR(ToSymbols(a, num_vertices, &h, &sy));
    sy.positions = geometry.positions;
    sy.surface_normals = geometry.surface_normals;
    sy.corner_uv = geometry.corner_uv;
    sy.later_copy = &later_copy;
    if (h.kind == AttributeKind::kWeights && h.quantized() && h.components > 1) {
      // Weights that sum to 1 keep summing to 1.
      h.unit_sum = true;
      for (uint32_t v = 0; v < num_vertices && h.unit_sum; ++v) {
        double sum = 0;
        for (int j = 0; j < h.components; ++j) sum += a.values[size_t(v) * h.components + j];
        h.unit_sum = std::abs(sum - 1.0) <= 1e-3;
      }
    }
    // Every predictor; the smallest payload kept.
    std::vector<uint8_t> best;
    std::vector<int64_t> best_symbols;
    // kTangent uses the first earlier 2-component texture coordinates.
    int tangent_ref = -1, normal_ref = -1;
    for (size_t k = 0; k < values.size() && tangent_ref < 0; ++k) {
      if (values[k].kind == AttributeKind::kTexcoord && values[k].components == 2) tangent_ref = int(k);
    }
    // kTangentNormal: the first earlier 3-component normals.
    for (size_t k = 0; k < values.size() && normal_ref < 0; ++k) {
      if (values[k].kind == AttributeKind::kNormal && values[k].components == 3) normal_ref = int(k);
    }
    bool first = true;
    // The first forced predictor that applies is the only one tried.
    int forced = -1;
    for (int f : force) {
      if (f >= 0 && f <= 255 && (f & ~kPredictCopiesFlag) < int(AttributePredictor::kNumPredictors) &&
          (!(f & kPredictCopiesFlag) || copies) && PredictorApplies(h, geometry, uint8_t(f & ~kPredictCopiesFlag)) &&
          (!IsTangentPredictor(uint8_t(f & ~kPredictCopiesFlag)) || tangent_ref >= 0) &&
          ((f & ~kPredictCopiesFlag) != int(AttributePredictor::kTangentNormal) || normal_ref >= 0)) {
        forced = f;
        break;
      }
    }
    AttributeStats st;
    for (int q = 0; q < 2 * int(AttributePredictor::kNumPredictors); ++q) {
      const int num = int(AttributePredictor::kNumPredictors);
      const uint8_t p = uint8_t(q % num) | (q >= num ? kPredictCopiesFlag : 0);
      if (forced >= 0 && p != uint8_t(forced)) continue;
      if ((p & kPredictCopiesFlag) && !copies) continue;
      if (!PredictorApplies(h, geometry, uint8_t(p & ~kPredictCopiesFlag))) continue;
      // The surface predictions read floating-point maps and surfaces that
      // another decoder need not reproduce bit for bit: only when asked.
      if (IsSurfacePredictor(uint8_t(p & ~kPredictCopiesFlag)) && forced < 0) continue;
      const uint8_t base = p & ~kPredictCopiesFlag;
      sy.normals = nullptr;
      if (IsTangentPredictor(base)) {
        if (tangent_ref < 0) continue;
        sy.texcoords = &values[size_t(tangent_ref)].values;
      }
      if (base == uint8_t(AttributePredictor::kTangentNormal)) {
        if (normal_ref < 0) continue;
        sy.normals = &values[size_t(normal_ref)].values;
      }
      RangeEncoder enc;
      Io<true> io;
      io.e = &enc;
      // kSurfaceNormal may trade a symbol for another of the same direction
      // (OctReduce); every trial starts from the input's.
      Symbols trial = sy;
      SM_RETURN_IF_ERROR(CodeSymbols(io, adj, indices, num_vertices, p, &trial));
      std::vector<uint8_t> bytes = enc.Finish();
      st.tried.emplace_back(AttributePredictorName(p), bytes.size());
      if (first || bytes.size() < best.size()) {
        first = false;
        best_symbols = std::move(trial.s);
        best = std::move(bytes);
        h.predictor = p;
        h.ref = IsTangentPredictor(base) ? uint8_t(tangent_ref) : 0;
        h.normal_ref = base == uint8_t(AttributePredictor::kTangentNormal) ? uint8_t(normal_ref) : 0;
      }
    }
    h.size = best.size();
    sy.s = std::move(best_symbols);
    st.kind = a.kind;
    st.components = a.components;
    st.bits = h.bits;
    st.predictor = AttributePredictorName(h.predictor);
    st.bytes = h.EntryBytes() + best.size();  // its header entry and payload
    stats->push_back(st);
    header.attributes.push_back(h);
    payloads.push_back(std::move(best));
    values.emplace_back();
    ToValues(h, sy, num_vertices, &values.back());
  }
  ByteWriter w;
  header.Write(&w);
  for (const auto& p : payloads) w.PutBytes(p);
  *payload = w.Take();
  *minor = header.MinorVersion();
  if (decoded) *decoded = std::move(values);
  return Status::Ok();
}

Status DecodeAttributes(ByteReader* r, int minor, const std::vector<uint32_t>& indices,
                        const std::vector<uint8_t>& later_copy, const AttributeGeometry& geometry,
                        std::vector<MeshAttribute>* attributes) {
  const uint32_t num_vertices = uint32_t(later_copy.size());
  AttributesHeader header;
  SM_RETURN_IF_ERROR(header.Read(r, minor));
  uint64_t total = 0;
  for (const AttributeHeader& h : header.attributes) total += h.size;
  if (total != r->remaining()) return Corrupt("attributes: payload sizes differ from the section length");
  // Memory is proportional to the vertex and face counts, which the
  // connectivity already bounds by the stream size.
  const Adjacency adj = BuildAdjacency(indices, num_vertices);
  attributes->clear();
  for (const AttributeHeader& h : header.attributes) {
    const uint8_t* bytes;
    SM_RETURN_IF_ERROR(r->GetBytes(size_t(h.size), &bytes));
    Symbols sy;
    SetDomains(h, &sy);
    sy.later_copy = &later_copy;
    if (!PredictorApplies(h, geometry, uint8_t(h.predictor & ~kPredictCopiesFlag))) {
      return Corrupt(std::string("attributes: a ") + AttributePredictorName(h.predictor) + " prediction of a " +
                     AttributeKindName(h.kind) + " attribute" +
                     (geometry.positions ? " in mode tg" : " in mode bspline"));
    }
    sy.positions = geometry.positions;
    sy.surface_normals = geometry.surface_normals;
    sy.corner_uv = geometry.corner_uv;
    const uint8_t base = h.predictor & ~kPredictCopiesFlag;
    if (IsTangentPredictor(base)) {
      sy.texcoords = &(*attributes)[h.ref].values;  // decoded before this one
    }
    if (base == uint8_t(AttributePredictor::kTangentNormal)) sy.normals = &(*attributes)[h.normal_ref].values;
    RangeDecoder dec(bytes, size_t(h.size));
    Io<false> io;
    io.d = &dec;
    SM_RETURN_IF_ERROR(CodeSymbols(io, adj, indices, num_vertices, h.predictor, &sy));
    SM_RETURN_IF_ERROR(DecoderStatus(dec, "attributes", true));
    MeshAttribute a;
    ToValues(h, sy, num_vertices, &a);
    attributes->push_back(std::move(a));
  }
  return Status::Ok();
}

}  // namespace splinemesh
