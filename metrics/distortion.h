// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Surface distortion between two triangle meshes, in the style of MESH
// (N. Aspert, D. Santa-Cruz and T. Ebrahimi, "MESH: Measuring errors between
// surfaces using the Hausdorff distance", 2002) and Metro (P. Cignoni, C.
// Rocchini and R. Scopigno, 1998): both surfaces are sampled densely and
// uniformly by area (plus their vertices), and every sample's exact distance
// to the other surface is found through a BVH (Embree's point queries).
// Mean and RMS are area-weighted (surface integrals); the maximum also sees
// the vertices. Vertices no triangle uses are ignored, for the box too.
// Figures are relative to the diagonal of the reference's bounding box.
#ifndef SPLINEMESH_METRICS_DISTORTION_H_
#define SPLINEMESH_METRICS_DISTORTION_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

struct DistortionOptions {
  // Area samples per surface (spread over the triangles by area), on top of
  // the vertices. 0: 10 per vertex of the larger mesh, at least 100000.
  size_t samples = 0;
  // Test vertex i is reference vertex (*vertex_map)[i] (an encoder's
  // vertex_map), for the normal angle; without it vertices correspond by
  // index when the counts agree.
  const std::vector<uint32_t>* vertex_map = nullptr;
  // Test face j is reference face (*face_map)[j] (an encoder's face_map; its
  // corners may be rotated). The coded face bounds each sample's search, so
  // measuring is faster and every figure the same, whatever faces it pairs.
  // Empty or null: none. A map of the wrong size or with an entry out of
  // range is an error.
  const std::vector<uint32_t>* face_map = nullptr;
};

struct OneSided {
  double max = 0, mean = 0, rms = 0;  // absolute distances
  double normal_deviation = 0;        // degrees, area-weighted mean (see Distortion)
  size_t samples = 0;
};

struct Distortion {
  double diagonal = 0;     // of the reference's bounding box
  OneSided forward;        // reference samples to the test surface
  OneSided backward;       // test samples to the reference surface
  // Relative to the diagonal. Symmetric: the larger of the two directions.
  double hausdorff = 0, mean = 0, rms = 0;
  double psnr = 0;         // 20 log10(diagonal / RMS distance); +inf if 0
  // Mean angle (degrees) between area-weighted vertex normals of
  // corresponding vertices (DistortionOptions::vertex_map, else the same
  // index when the vertex counts agree); -1 when there is no correspondence.
  double normal_angle = -1;
  // The visual metric, which needs no correspondence: the area-weighted
  // mean angle (degrees) between the shading normal at a surface sample
  // (area-weighted vertex normals, interpolated) and the other surface's
  // shading normal at the sample's closest point; the larger of the two
  // directions. Noise that the distances barely see (a vertex off by a
  // fraction of an edge across the surface) turns each of its triangles and
  // shows as speckle in a render; this counts it.
  double normal_deviation = 0;
};

// A reference mesh prepared for measuring many test meshes against it, as
// a rate search measures dozens of candidates: its BVH and its samples are
// made on first use and kept (up to kMaxCachedSamples samples in all, over
// the sample counts asked for; beyond, they are made per measurement).
// Thread-safe. `reference` must outlive it and not change.
class DistortionReference {
 public:
  static constexpr size_t kMaxCachedSamples = size_t(1) << 22;  // 160 MB
  explicit DistortionReference(const Mesh& reference);
  ~DistortionReference();
  DistortionReference(const DistortionReference&) = delete;
  DistortionReference& operator=(const DistortionReference&) = delete;
  const Mesh& mesh() const { return mesh_; }

 private:
  friend Result<Distortion> MeasureDistortion(const DistortionReference& reference, const Mesh& test,
                                              const DistortionOptions& options);
  struct Cache;
  const Mesh& mesh_;
  std::unique_ptr<Cache> cache_;
};

// Fails on meshes without triangles or with indices out of range.
Result<Distortion> MeasureDistortion(const DistortionReference& reference, const Mesh& test,
                                     const DistortionOptions& options = DistortionOptions());
// The same, preparing the reference for this measurement only.
Result<Distortion> MeasureDistortion(const Mesh& reference, const Mesh& test,
                                     const DistortionOptions& options = DistortionOptions());

// Area-weighted vertex normals, normalized (3 per vertex; zero where a
// vertex is on no face of nonzero area): the normals the metric's shading
// and normal angle use.
std::vector<double> AreaWeightedUnitNormals(const Mesh& mesh);

// Distance from a point to a triangle (exact, double precision).
double PointTriangleDistance(const double p[3], const double a[3], const double b[3], const double c[3]);

}  // namespace splinemesh

#endif  // SPLINEMESH_METRICS_DISTORTION_H_
