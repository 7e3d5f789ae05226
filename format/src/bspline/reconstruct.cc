// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/reconstruct.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "bspline/parameterization.h"
#include "bspline/patch_disc.h"
#include "bspline/surface_fit.h"
#include "core/parallel.h"

namespace splinemesh {

void BilinearBase(const double* corners, uint32_t n, uint32_t i, uint32_t j, double out[3]) {
  const double s = n > 1 ? double(i) / double(n - 1) : 0.0, t = n > 1 ? double(j) / double(n - 1) : 0.0;
  for (int c = 0; c < 3; ++c) {
    out[c] = (1 - s) * (1 - t) * corners[c] + s * (1 - t) * corners[3 + c] + (1 - s) * t * corners[6 + c] +
             s * t * corners[9 + c];
  }
}

std::vector<double> ControlPoints(const std::vector<int32_t>& residual, const std::vector<double>& corners,
                                  const Box& rbox, uint32_t n) {
  std::vector<double> ctl(residual.size());
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      double base[3];
      BilinearBase(corners.data(), n, i, j, base);
      for (int c = 0; c < 3; ++c) {
        const size_t at = 3 * (size_t(j) * n + i) + c;
        ctl[at] = base[c] + rbox.Dequantize(c, residual[at]);
      }
    }
  }
  return ctl;
}

Status ParameterizePatches(const Patches& P, const std::vector<std::vector<FaceId>>& faces, PatchMaps* maps,
                           bool keep_triangles, SolverOrdering ordering) {
  maps->uv.assign(P.num_patches, {});
  maps->wedge_welded.assign(P.num_patches, {});
  maps->boundary.assign(P.num_patches, 0);
  maps->ms.assign(P.num_patches, 0.0);
  maps->triangles.assign(keep_triangles ? P.num_patches : 0, {});
  const std::vector<uint32_t> local = LocalFaceIndex(faces, P.face_patch.size());
  auto one = [&](uint32_t p) -> Status {
    const PatchDisc d = BuildPatchDisc(P.surface, P.face_patch, p, faces[p], P.cut, &local);
    if (!d.is_disc()) return Corrupt("patches: patch " + std::to_string(p) + " is not a disc");
    const auto t0 = std::chrono::steady_clock::now();
    SM_RETURN_IF_ERROR(Parameterize(d, P.stretch_steps, &maps->uv[p], ordering));
    maps->ms[p] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    maps->wedge_welded[p].resize(d.num_wedges());
    for (Wedge w(0); w < Wedge(d.num_wedges()); ++w) maps->wedge_welded[p][w] = P.surface.welded_of[d.wedge_vertex[w]];
    maps->boundary[p] = uint32_t(d.loops[0].size());
    if (keep_triangles) maps->triangles[p] = d.corner_wedge;
    return Status::Ok();
  };
  // Largest patches first, so that no thread is left with a large one at
  // the end (each patch's work depends only on the patch: the same maps
  // whatever the order and thread count); the error reported is the lowest
  // failing patch's, as the spec says.
  std::vector<uint32_t> order(P.num_patches);
  for (uint32_t p = 0; p < P.num_patches; ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return faces[a].size() > faces[b].size(); });
  std::vector<Status> status(P.num_patches);
  (void)ParallelFor(P.num_patches, 0, [&](uint32_t i) -> Status {
    status[order[i]] = one(order[i]);
    return Status::Ok();
  });
  for (const Status& st : status) {
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

std::vector<uint8_t> EvaluatedVertices(const PatchMaps& maps, uint32_t num_welded) {
  std::vector<uint8_t> out(num_welded, 0);
  for (const auto& ww : maps.wedge_welded) {
    for (WeldedVertex w : ww) out[w.value()] = 1;
  }
  return out;
}

Status EvaluatePatches(const Patches& P, const PatchMaps& maps, const std::vector<std::vector<double>>& control,
                       const std::vector<float>& fixed, std::vector<float>* positions) {
  const BSplineBasis basis{int(P.grid), P.degree};
  std::vector<std::vector<double>> xyz(P.num_patches);
  SM_RETURN_IF_ERROR(ParallelFor(P.num_patches, 0, [&](uint32_t p) -> Status {
    const std::vector<double>& uv = maps.uv[p];
    xyz[p].resize(maps.wedge_welded[p].size() * 3);
    for (size_t w = 0; w < maps.wedge_welded[p].size(); ++w) {
      EvaluateSurface(basis, control[p].data(), uv[2 * w], uv[2 * w + 1], &xyz[p][3 * w]);
    }
    return Status::Ok();
  }));
  const size_t num_welded = fixed.size() / 3;
  std::vector<double> sum(num_welded * 3, 0.0);
  std::vector<uint32_t> count(num_welded, 0);
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    for (size_t w = 0; w < maps.wedge_welded[p].size(); ++w) {
      const size_t v = maps.wedge_welded[p][Wedge(uint32_t(w))].value();
      for (int k = 0; k < 3; ++k) sum[3 * v + k] += xyz[p][3 * w + k];
      ++count[v];
    }
  }
  positions->resize(num_welded * 3);
  for (size_t v = 0; v < num_welded; ++v) {
    for (int k = 0; k < 3; ++k) {
      (*positions)[3 * v + k] = count[v] ? float(sum[3 * v + k] / count[v]) : fixed[3 * v + k];
    }
  }
  return Status::Ok();
}

void SurfaceFramesOf(const Patches& P, const PatchMaps& maps, const std::vector<std::vector<double>>& control,
                     uint32_t num_welded, SurfaceFrames* frames) {
  const BSplineBasis basis{int(P.grid), P.degree};
  // The full surface's face of each patch face (P.surface keeps the full
  // surface's order without the tg components' faces).
  const ComponentSplit& cs = P.split;
  std::vector<uint8_t> is_tg(cs.num_components, 0);
  for (uint32_t c : cs.tg_components) is_tg[c] = 1;
  std::vector<uint32_t> full_face;
  full_face.reserve(P.surface.num_faces());
  for (uint32_t f = 0; f < cs.full.num_faces(); ++f) {
    if (!is_tg[cs.component[f]]) full_face.push_back(f);
  }
  frames->corner_uv.assign(size_t(cs.full.num_faces()) * 6, std::nan(""));
  const std::vector<std::vector<FaceId>> faces = FacesByPatch(P.face_patch, P.num_patches);
  std::vector<std::vector<double>> wedge_normal(P.num_patches);
  (void)ParallelFor(P.num_patches, 0, [&](uint32_t p) -> Status {
    const std::vector<double>& uv = maps.uv[p];
    const std::vector<uint32_t>& tri = maps.triangles[p];
    double area = 0;
    for (size_t i = 0; i < faces[p].size(); ++i) {
      const uint32_t f = full_face[faces[p][i]];
      const double* a = &uv[2 * size_t(tri[3 * i])];
      const double* b = &uv[2 * size_t(tri[3 * i + 1])];
      const double* c = &uv[2 * size_t(tri[3 * i + 2])];
      area += (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
      for (int k = 0; k < 3; ++k) {
        frames->corner_uv[6 * size_t(f) + 2 * k] = uv[2 * size_t(tri[3 * i + k])];
        frames->corner_uv[6 * size_t(f) + 2 * k + 1] = uv[2 * size_t(tri[3 * i + k]) + 1];
      }
    }
    if (!frames->with_normals) return Status::Ok();
    const double sigma = area < 0 ? -1.0 : 1.0;
    std::vector<double>& out = wedge_normal[p];
    out.assign(maps.wedge_welded[p].size() * 3, 0.0);
    for (size_t w = 0; w < maps.wedge_welded[p].size(); ++w) {
      double n[3];
      EvaluateSurfaceNormal(basis, control[p].data(), uv[2 * w], uv[2 * w + 1], n);
      const double len = std::sqrt((n[0] * n[0] + n[1] * n[1]) + n[2] * n[2]);
      if (!(len > 0) || !std::isfinite(len)) continue;
      for (int k = 0; k < 3; ++k) out[3 * w + k] = sigma * n[k] / len;
    }
    return Status::Ok();
  });
  frames->normals.clear();
  if (!frames->with_normals) return;
  frames->normals.assign(size_t(num_welded) * 3, 0.0);
  for (uint32_t p = 0; p < P.num_patches; ++p) {
    for (size_t w = 0; w < maps.wedge_welded[p].size(); ++w) {
      const size_t v = maps.wedge_welded[p][Wedge(uint32_t(w))].value();
      for (int k = 0; k < 3; ++k) frames->normals[3 * v + k] += wedge_normal[p][3 * w + k];
    }
  }
}

std::vector<std::vector<double>> PatchControlPoints(const Patches& P, const std::vector<int32_t>& image,
                                                    const std::vector<std::vector<double>>& corners, const Box& rbox) {
  const GridLayout g = MakeLayout(P.num_patches, P.grid);
  std::vector<std::vector<double>> control(P.num_patches);
  for (uint32_t p = 0; p < P.num_patches; ++p) control[p] = ControlPoints(FromImage(g, image, p), corners[p], rbox, P.grid);
  return control;
}

Status Reconstruct(const Patches& P, const PatchMaps& maps, const std::vector<int32_t>& image,
                   const std::vector<std::vector<double>>& corners, const Box& rbox, const std::vector<float>& fixed,
                   std::vector<float>* positions) {
  return EvaluatePatches(P, maps, PatchControlPoints(P, image, corners, rbox), fixed, positions);
}

}  // namespace splinemesh
