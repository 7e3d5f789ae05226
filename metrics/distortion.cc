// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "distortion.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "scale.h"

namespace splinemesh {

namespace {

struct V3 {
  double x, y, z;
};
V3 Sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double Dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Cross(const V3& a, const V3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 Mad(const V3& a, const V3& b, double s) { return {a.x + s * b.x, a.y + s * b.y, a.z + s * b.z}; }

// Closest point on triangle abc to p (C. Ericson, "Real-Time Collision
// Detection", 2005, section 5.1.5).
V3 ClosestOnTriangle(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V3 bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Mad(a, ab, d1 / (d1 - d3));
  const V3 cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Mad(a, ac, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return Mad(b, Sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return Mad(Mad(a, ab, v), ac, w);
}

std::vector<V3> VertexNormals(const Mesh& m) {
  std::vector<V3> n(m.num_vertices(), V3{0, 0, 0});
  auto P = [&](uint32_t v) { return V3{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]}; };
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    const uint32_t* t = &m.indices[3 * f];
    const V3 fn = Cross(Sub(P(t[1]), P(t[0])), Sub(P(t[2]), P(t[0])));
    for (int k = 0; k < 3; ++k) n[t[k]] = Mad(n[t[k]], fn, 1.0);
  }
  return n;
}

std::vector<V3> UnitVertexNormals(const Mesh& m) {
  std::vector<V3> n = VertexNormals(m);
  for (V3& x : n) {
    const double len = std::sqrt(Dot(x, x));
    x = len > 0 ? V3{x.x / len, x.y / len, x.z / len} : V3{0, 0, 0};
  }
  return n;
}

struct DeviceDeleter {
  void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
  void operator()(RTCScene s) const { rtcReleaseScene(s); }
};

// A BVH over a mesh's triangles that answers exact nearest distances.
class Surface {
 public:
  Status Build(const Mesh& m) {
    mesh_ = &m;
    device_.reset(rtcNewDevice("threads=1"));
    if (!device_) return Internal("Embree: cannot create a device");
    scene_.reset(rtcNewScene(device_.get()));
    RTCGeometry geom = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), std::max<size_t>(1, m.num_vertices())));
    unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(unsigned), m.num_faces()));
    if (vb == nullptr || ib == nullptr) {
      rtcReleaseGeometry(geom);
      return Internal("Embree: cannot allocate buffers");
    }
    std::copy(m.positions.begin(), m.positions.end(), vb);
    std::copy(m.indices.begin(), m.indices.end(), ib);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_.get(), geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_.get());
    normals_ = UnitVertexNormals(m);
    float extent = 0;
    for (float x : m.positions) extent = std::max(extent, std::abs(x));
    extent_ = extent;
    return Status::Ok();
  }

  // `bound`: a distance known not to be exceeded (infinity if none); the
  // tighter, the fewer triangles the BVH visits. Infinity when no face lies
  // within it.
  double Distance(const V3& p, double bound = std::numeric_limits<double>::infinity(), uint32_t* face = nullptr,
                  V3* closest = nullptr) const {
    // The query is in floats: the point rounded, the boxes tested in float.
    // A radius of exactly a triangle's distance can miss it (an axis-aligned
    // triangle's box is as far as the triangle), so every radius gets a
    // margin of a few float ulps of the coordinates.
    const double largest = std::max({double(extent_), std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    const double slack = largest * 0x1p-20;
    Query q{this, p, bound, std::numeric_limits<double>::infinity(), 0, p, slack};
    RTCPointQuery query;
    query.x = float(p.x);
    query.y = float(p.y);
    query.z = float(p.z);
    query.time = 0;
    query.radius = std::isfinite(bound) ? Radius(bound, slack) : std::numeric_limits<float>::infinity();
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    rtcPointQuery(scene_.get(), &query, &ctx, Callback, &q);
    if (face) *face = q.face;
    if (closest) *closest = q.closest;
    return q.best;
  }

  // Distance from p to face f alone: a bound for Distance, computed as
  // Distance computes each face's.
  double FaceDistance(uint32_t f, const V3& p) const {
    const V3 d = Sub(ClosestOnFace(f, p), p);
    return std::sqrt(Dot(d, d));
  }

  // The shading normal (area-weighted vertex normals, normalized, then
  // interpolated and normalized) at point c of face f; zero when it has
  // none (a degenerate neighbourhood).
  V3 ShadingNormal(uint32_t f, const V3& c) const {
    const uint32_t* t = &mesh_->indices[3 * f];
    const V3 a = P(t[0]), b = P(t[1]), d = P(t[2]);
    // Barycentric coordinates of c (it lies on the triangle).
    const V3 v0 = Sub(b, a), v1 = Sub(d, a), v2 = Sub(c, a);
    const double d00 = Dot(v0, v0), d01 = Dot(v0, v1), d11 = Dot(v1, v1), d20 = Dot(v2, v0), d21 = Dot(v2, v1);
    const double den = d00 * d11 - d01 * d01;
    double w1 = 1.0 / 3, w2 = 1.0 / 3;
    if (den > 0) {
      w1 = std::clamp((d11 * d20 - d01 * d21) / den, 0.0, 1.0);
      w2 = std::clamp((d00 * d21 - d01 * d20) / den, 0.0, 1.0 - w1);
    }
    const double w[3] = {1.0 - w1 - w2, w1, w2};
    V3 n{0, 0, 0};
    for (int k = 0; k < 3; ++k) n = Mad(n, normals_[t[k]], w[k]);
    const double len = std::sqrt(Dot(n, n));
    return len > 0 ? V3{n.x / len, n.y / len, n.z / len} : V3{0, 0, 0};
  }

 private:
  struct Query {
    const Surface* self;
    V3 p;
    double limit;  // faces farther than the bound are not taken
    double best;
    uint32_t face;
    V3 closest;
    double slack;  // absolute margin of every radius
  };
  static float Radius(double distance, double slack) {
    return std::nextafter(float(distance * (1 + 1e-6) + slack), std::numeric_limits<float>::infinity());
  }
  V3 P(uint32_t v) const {
    return {mesh_->positions[3 * v], mesh_->positions[3 * v + 1], mesh_->positions[3 * v + 2]};
  }
  V3 ClosestOnFace(uint32_t f, const V3& p) const {
    const uint32_t* t = &mesh_->indices[3 * f];
    return ClosestOnTriangle(p, P(t[0]), P(t[1]), P(t[2]));
  }
  static bool Callback(RTCPointQueryFunctionArguments* args) {
    Query* q = static_cast<Query*>(args->userPtr);
    const uint32_t f = args->primID;
    const V3 c = q->self->ClosestOnFace(f, q->p);
    const V3 d = Sub(c, q->p);
    const double dist = std::sqrt(Dot(d, d));
    if (dist <= q->limit && dist < q->best) {
      q->best = dist;
      q->face = f;
      q->closest = c;
      // Shrink the search, with the margin for float rounding.
      args->query->radius = std::min(args->query->radius, Radius(dist, q->slack));
      return true;
    }
    return false;
  }

  const Mesh* mesh_ = nullptr;
  std::vector<V3> normals_;  // unit area-weighted vertex normals (zero where none)
  float extent_ = 0;         // the largest absolute coordinate
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device_;
  std::unique_ptr<RTCSceneTy, SceneDeleter> scene_;
};

Status CheckMesh(const Mesh& m, const char* what) {
  if (m.num_faces() == 0) return InvalidArgument(std::string(what) + " has no triangles");
  for (uint32_t i : m.indices) {
    if (i >= m.num_vertices()) return InvalidArgument(std::string(what) + " has an index out of range");
  }
  return Status::Ok();
}

// Samples of a mesh: the vertices that some triangle uses (weight 0: they
// count for the maximum only), then for each triangle the centroids of a
// k x k subdivision with k^2 about its share of `count`, each weighted by
// its area, so that mean and RMS are integrals over the surface whatever the
// rounding of k. Triangles too small for a share get their centroid.
struct Sample {
  V3 p;
  double weight;
  uint32_t face;  // the triangle it lies on (a vertex's: the first that uses it)
};

std::vector<Sample> Samples(const Mesh& m, size_t count) {
  std::vector<Sample> out;
  out.reserve(m.num_vertices() + count + m.num_faces());
  auto P = [&](uint32_t v) { return V3{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]}; };
  constexpr uint32_t kUnused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> first_face(m.num_vertices(), kUnused);
  for (size_t c = m.indices.size(); c-- > 0;) first_face[m.indices[c]] = uint32_t(c / 3);
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    if (first_face[v] != kUnused) out.push_back({P(v), 0.0, first_face[v]});
  }
  double total = 0;
  std::vector<double> area(m.num_faces());
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    const V3 a = P(m.indices[3 * f]), b = P(m.indices[3 * f + 1]), c = P(m.indices[3 * f + 2]);
    const V3 n = Cross(Sub(b, a), Sub(c, a));
    area[f] = 0.5 * std::sqrt(Dot(n, n));
    total += area[f];
  }
  if (!(total > 0)) return out;
  for (uint32_t f = 0; f < m.num_faces(); ++f) {
    if (!(area[f] > 0)) continue;
    const double share = double(count) * area[f] / total;
    const int k = std::max(1, int(std::lround(std::sqrt(share))));
    const double w = area[f] / (double(k) * double(k));
    const V3 a = P(m.indices[3 * f]), b = P(m.indices[3 * f + 1]), c = P(m.indices[3 * f + 2]);
    const V3 u = Sub(b, a), v = Sub(c, a);
    // Sub-triangle centroids of the k x k subdivision: (i + 1/3, j + 1/3)
    // and (i + 2/3, j + 2/3) in units of 1/k, inside i + j < k.
    for (int i = 0; i < k; ++i) {
      for (int j = 0; i + j < k; ++j) {
        out.push_back({Mad(Mad(a, u, (i + 1.0 / 3) / k), v, (j + 1.0 / 3) / k), w, f});
        if (i + j + 1 < k) out.push_back({Mad(Mad(a, u, (i + 2.0 / 3) / k), v, (j + 2.0 / 3) / k), w, f});
      }
    }
  }
  return out;
}

constexpr uint32_t kNoFace = std::numeric_limits<uint32_t>::max();

// Distances of all samples, on up to as many threads as the machine has.
// The samples go in a fixed number of chunks whose partial sums are added
// in order, so the figures do not depend on the thread count. `hint` (may
// be null): for each face of `from`, a face of `to` near it (kNoFace if
// none), whose distance bounds the search.
OneSided Measure(const std::vector<Sample>& samples, const Surface& from, const Surface& to,
                 const std::vector<uint32_t>* hint) {
  constexpr size_t kChunks = 16;
  struct Partial {
    double max = 0, sum = 0, sum2 = 0, weight = 0, angle = 0, angle_weight = 0;
  };
  std::vector<Partial> parts(kChunks);
  auto run_chunk = [&](size_t c) {
    Partial& r = parts[c];
    const size_t begin = samples.size() * c / kChunks, end = samples.size() * (c + 1) / kChunks;
    // Consecutive samples are close (same triangle): the previous distance
    // plus the step between them bounds this one (triangle inequality).
    double prev_d = std::numeric_limits<double>::infinity();
    V3 prev_p{0, 0, 0};
    for (size_t i = begin; i < end; ++i) {
      const V3 step = Sub(samples[i].p, prev_p);
      uint32_t face = 0;
      V3 closest{0, 0, 0};
      double bound = prev_d + std::sqrt(Dot(step, step));
      // The same triangle, coded: for a mesh whose connectivity survived,
      // about the error itself, usually well below the step between samples.
      if (hint && (*hint)[samples[i].face] != kNoFace) {
        bound = std::min(bound, to.FaceDistance((*hint)[samples[i].face], samples[i].p));
      }
      // A bound only prunes the search: one too tight finds nothing, and
      // the search is repeated without it, so every figure stays exact.
      double d = to.Distance(samples[i].p, bound * (1 + 1e-9) + 1e-30, &face, &closest);
      if (!std::isfinite(d)) d = to.Distance(samples[i].p, std::numeric_limits<double>::infinity(), &face, &closest);
      if (samples[i].weight > 0 && std::isfinite(d)) {
        const V3 na = from.ShadingNormal(samples[i].face, samples[i].p), nb = to.ShadingNormal(face, closest);
        if (Dot(na, na) > 0 && Dot(nb, nb) > 0) {
          r.angle += samples[i].weight * std::acos(std::clamp(Dot(na, nb), -1.0, 1.0));
          r.angle_weight += samples[i].weight;
        }
      }
      prev_d = d;
      prev_p = samples[i].p;
      r.max = std::max(r.max, d);
      r.sum += samples[i].weight * d;
      r.sum2 += samples[i].weight * d * d;
      r.weight += samples[i].weight;
    }
  };
  const size_t threads =
      samples.size() < 20000 ? 1 : std::clamp<size_t>(std::thread::hardware_concurrency(), 1, kChunks);
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (size_t c = t; c < kChunks; c += threads) run_chunk(c);
    });
  }
  for (size_t c = 0; c < kChunks; c += threads) run_chunk(c);
  for (std::thread& th : pool) th.join();
  OneSided r;
  double sum = 0, sum2 = 0, weight = 0, angle = 0, angle_weight = 0;
  for (const Partial& p : parts) {
    r.max = std::max(r.max, p.max);
    sum += p.sum;
    sum2 += p.sum2;
    weight += p.weight;
    angle += p.angle;
    angle_weight += p.angle_weight;
  }
  if (angle_weight > 0) r.normal_deviation = angle / angle_weight * 180.0 / 3.14159265358979323846;
  r.samples = samples.size();
  if (weight > 0) {
    r.mean = sum / weight;
    r.rms = std::sqrt(sum2 / weight);
  }
  return r;
}

}  // namespace

std::vector<double> AreaWeightedUnitNormals(const Mesh& mesh) {
  std::vector<double> out;
  out.reserve(size_t(mesh.num_vertices()) * 3);
  for (const V3& n : UnitVertexNormals(mesh)) out.insert(out.end(), {n.x, n.y, n.z});
  return out;
}

double PointTriangleDistance(const double p[3], const double a[3], const double b[3], const double c[3]) {
  const V3 q = ClosestOnTriangle({p[0], p[1], p[2]}, {a[0], a[1], a[2]}, {b[0], b[1], b[2]}, {c[0], c[1], c[2]});
  const V3 d = Sub(q, {p[0], p[1], p[2]});
  return std::sqrt(Dot(d, d));
}

struct DistortionReference::Cache {
  std::once_flag built;
  Status status;
  Surface surface;
  double diagonal = 0;
  std::mutex mutex;  // guards samples
  std::map<size_t, std::shared_ptr<const std::vector<Sample>>> samples;  // by count
  size_t cached = 0;                                                      // samples held, in all
};

DistortionReference::DistortionReference(const Mesh& reference) : mesh_(reference), cache_(std::make_unique<Cache>()) {}
DistortionReference::~DistortionReference() = default;

Result<Distortion> MeasureDistortion(const Mesh& reference, const Mesh& test, const DistortionOptions& options) {
  return MeasureDistortion(DistortionReference(reference), test, options);
}

Result<Distortion> MeasureDistortion(const DistortionReference& ref, const Mesh& test,
                                     const DistortionOptions& options) {
  const Mesh& reference = ref.mesh();
  DistortionReference::Cache& cache = *ref.cache_;
  std::call_once(cache.built, [&] {
    cache.status = CheckMesh(reference, "the reference mesh");
    if (!cache.status.ok()) return;
    cache.status = cache.surface.Build(reference);
    cache.diagonal = UsedScale(reference).diagonal;  // the box of the vertices the triangles use
  });
  SM_RETURN_IF_ERROR(cache.status);
  SM_RETURN_IF_ERROR(CheckMesh(test, "the test mesh"));
  Distortion d;
  d.diagonal = cache.diagonal;
  const size_t count = options.samples > 0
                           ? options.samples
                           : std::max<size_t>(100000, 10 * std::max(reference.num_vertices(), test.num_vertices()));
  // Face hints both ways: test face j is reference face (*face_map)[j].
  std::vector<uint32_t> test_of_ref;
  const std::vector<uint32_t>* ref_of_test = nullptr;
  if (const std::vector<uint32_t>* fm = options.face_map; fm && !fm->empty()) {
    if (fm->size() != test.num_faces()) return InvalidArgument("distortion: face map size differs from the test mesh");
    test_of_ref.assign(reference.num_faces(), kNoFace);
    for (uint32_t j = 0; j < fm->size(); ++j) {
      if ((*fm)[j] >= reference.num_faces()) return InvalidArgument("distortion: face map entry out of range");
      test_of_ref[(*fm)[j]] = j;
    }
    ref_of_test = fm;
  }
  // The test's samples while its BVH is built.
  auto test_samples = std::async(std::launch::async, [&] { return Samples(test, count); });
  std::shared_ptr<const std::vector<Sample>> ref_samples;
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    if (auto it = cache.samples.find(count); it != cache.samples.end()) ref_samples = it->second;
  }
  Surface test_surface;
  const Status built = test_surface.Build(test);
  if (!ref_samples) {
    ref_samples = std::make_shared<const std::vector<Sample>>(Samples(reference, count));
    std::lock_guard<std::mutex> lock(cache.mutex);
    if (cache.cached + ref_samples->size() <= DistortionReference::kMaxCachedSamples &&
        cache.samples.emplace(count, ref_samples).second) {
      cache.cached += ref_samples->size();
    }
  }
  const std::vector<Sample> samples_of_test = test_samples.get();
  SM_RETURN_IF_ERROR(built);
  d.forward = Measure(*ref_samples, cache.surface, test_surface, test_of_ref.empty() ? nullptr : &test_of_ref);
  d.backward = Measure(samples_of_test, test_surface, cache.surface, ref_of_test);
  d.normal_deviation = std::max(d.forward.normal_deviation, d.backward.normal_deviation);
  const double diag = d.diagonal > 0 ? d.diagonal : 1.0;
  d.hausdorff = std::max(d.forward.max, d.backward.max) / diag;
  d.mean = std::max(d.forward.mean, d.backward.mean) / diag;
  const double rms = std::max(d.forward.rms, d.backward.rms);
  d.rms = rms / diag;
  d.psnr = rms > 0 ? 20.0 * std::log10(diag / rms) : std::numeric_limits<double>::infinity();
  const std::vector<uint32_t>* map = options.vertex_map;
  if (map && map->size() != test.num_vertices()) return InvalidArgument("distortion: vertex map size differs from the test mesh");
  if (map || reference.num_vertices() == test.num_vertices()) {
    const std::vector<V3> na = VertexNormals(reference), nb = VertexNormals(test);
    double sum = 0;
    size_t n = 0;
    for (size_t v = 0; v < nb.size(); ++v) {
      const size_t r = map ? (*map)[v] : v;
      if (r >= na.size()) return InvalidArgument("distortion: vertex map entry out of range");
      const double la = std::sqrt(Dot(na[r], na[r])), lb = std::sqrt(Dot(nb[v], nb[v]));
      if (!(la > 0) || !(lb > 0)) continue;
      sum += std::acos(std::clamp(Dot(na[r], nb[v]) / (la * lb), -1.0, 1.0));
      ++n;
    }
    d.normal_angle = n ? sum / double(n) * 180.0 / 3.14159265358979323846 : 0.0;
  }
  return d;
}

}  // namespace splinemesh
