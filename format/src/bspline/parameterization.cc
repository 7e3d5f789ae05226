// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/parameterization.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>

namespace splinemesh {

namespace {

// The weighted Laplacian systems, solved with `Solver` (a sparse LDL^T
// whose fill-reducing ordering is its template argument: the ordering
// changes the rounding, not the exact solution).
template <typename Solver>
Status Solve(const PatchDisc& d, int stretch_steps, const std::vector<double>* wedge_xyz, std::vector<double>* uv_out) {
  const uint32_t nw = d.num_wedges();
  const uint32_t nf = uint32_t(d.faces.size());
  std::vector<double> uv(size_t(nw) * 2, 0.0);

  // Boundary to the square, starting at the wedge of lowest TG vertex id.
  std::vector<uint32_t> loop = d.loops[0];
  const size_t L = loop.size();
  size_t start = 0;
  for (size_t i = 1; i < L; ++i) {
    const uint32_t a = loop[i], b = loop[start];
    const TgVertex va = d.wedge_vertex[Wedge(a)], vb = d.wedge_vertex[Wedge(b)];
    if (va < vb || (va == vb && a < b)) start = i;
  }
  std::rotate(loop.begin(), loop.begin() + std::ptrdiff_t(start), loop.end());
  static const double kCorner[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
  // Corners: near the quarter points of the loop, the wedge with the fewest
  // faces (the sharpest boundary corner if every triangle were equilateral),
  // within a sixteenth of the loop; ties: the one nearest the quarter point,
  // then the earlier.
  std::vector<uint32_t> wedge_faces(nw, 0);
  for (uint32_t w : d.corner_wedge) ++wedge_faces[w];
  size_t corner_index[5];
  corner_index[0] = 0;
  for (int k = 1; k < 4; ++k) {
    const size_t q = (size_t(k) * L + 2) / 4;
    const size_t window = L / 16;
    size_t best = q;
    for (size_t off = 1; off <= window; ++off) {
      for (size_t cand : {q - std::min(q, off), q + off}) {
        if (cand <= corner_index[k - 1] || cand >= L) continue;
        const uint32_t fb = wedge_faces[loop[best]], fc = wedge_faces[loop[cand]];
        if (fc < fb) best = cand;
      }
    }
    corner_index[k] = std::max(best, corner_index[k - 1] + (L >= 4 ? 1 : 0));
  }
  corner_index[4] = L;
  std::vector<int8_t> fixed(nw, 0);
  for (int k = 0; k < 4; ++k) {
    const size_t a = corner_index[k], b = corner_index[k + 1];
    for (size_t i = a; i < b; ++i) {
      const double t = double(i - a) / double(b - a);
      const uint32_t w = loop[i];
      uv[2 * w] = kCorner[k][0] + t * (kCorner[k + 1][0] - kCorner[k][0]);
      uv[2 * w + 1] = kCorner[k][1] + t * (kCorner[k + 1][1] - kCorner[k][1]);
      fixed[w] = 1;
    }
  }

  // Interior unknowns.
  std::vector<int32_t> index(nw, -1);
  int32_t n = 0;
  for (uint32_t w = 0; w < nw; ++w) {
    if (!fixed[w]) index[w] = n++;
  }
  if (n == 0) {
    *uv_out = std::move(uv);
    return Status::Ok();
  }
  // Directed edges (i, j) of the wedge mesh, each undirected edge once per
  // direction: i's row gets weight w(i, j).
  // In increasing (i, j) order: bucketed by i, then each short row sorted
  // (the order of a global sort, at a fraction of its cost).
  std::vector<uint32_t> row_start(size_t(nw) + 1, 0);
  for (uint32_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) row_start[d.corner_wedge[3 * f + k] + 1] += 2;
  }
  for (uint32_t w = 0; w < nw; ++w) row_start[w + 1] += row_start[w];
  std::vector<uint32_t> column(row_start[nw]);
  {
    std::vector<uint32_t> fill(row_start.begin(), row_start.end() - 1);
    for (uint32_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = d.corner_wedge[3 * f + k], b = d.corner_wedge[3 * f + (k + 1) % 3];
        column[fill[a]++] = b;
        column[fill[b]++] = a;
      }
    }
  }
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  edges.reserve(column.size() / 2 + nw);
  for (uint32_t w = 0; w < nw; ++w) {
    const auto first = column.begin() + row_start[w], last = column.begin() + row_start[w + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it) {
      if (it == first || *it != *(it - 1)) edges.emplace_back(w, *it);
    }
  }
  std::vector<double> weight(edges.size(), 1.0);

  // The reference triangle every face is assumed to be in 3D; with
  // wedge_xyz, each face's own triangle, laid flat and scaled so that the
  // patch's mean edge is 1 as the equilateral one's (the stretch's clamps
  // and the folded faces' value are absolute; analysis only).
  const double kEquilateral[3][2] = {{0, 0}, {1, 0}, {0.5, 0.8660254037844386}};
  std::vector<std::array<double, 6>> face_ref;  // with wedge_xyz: per face, (x, y) of its 3 corners
  if (wedge_xyz != nullptr && nf > 0) {
    double sum = 0;
    for (uint32_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const double* a = &(*wedge_xyz)[3 * size_t(d.corner_wedge[3 * f + k])];
        const double* b = &(*wedge_xyz)[3 * size_t(d.corner_wedge[3 * f + (k + 1) % 3])];
        sum += std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
      }
    }
    const double ref_scale = sum > 0 ? 3.0 * nf / sum : 1.0;
    face_ref.resize(nf);
    for (uint32_t f = 0; f < nf; ++f) {
      std::array<double, 6>& r = face_ref[f];
      std::copy(&kEquilateral[0][0], &kEquilateral[0][0] + 6, r.begin());
      const double* a = &(*wedge_xyz)[3 * size_t(d.corner_wedge[3 * f])];
      const double* b = &(*wedge_xyz)[3 * size_t(d.corner_wedge[3 * f + 1])];
      const double* c = &(*wedge_xyz)[3 * size_t(d.corner_wedge[3 * f + 2])];
      const double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, g[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double len = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      const double x[3] = {e[1] * g[2] - e[2] * g[1], e[2] * g[0] - e[0] * g[2], e[0] * g[1] - e[1] * g[0]};
      const double height = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      if (!(len > 0) || !(height > 0)) continue;  // degenerate in 3D: the equilateral one
      r[2] = ref_scale * len;
      r[3] = 0;
      r[4] = ref_scale * (e[0] * g[0] + e[1] * g[1] + e[2] * g[2]) / len;
      r[5] = ref_scale * height / len;
    }
  }
  std::vector<double> face_stretch2(nf), vertex_stretch(nw);
  std::vector<uint32_t> vertex_faces(nw);

  Solver solver;
  bool analyzed = false;
  // The matrix keeps its pattern from step to step: built once, then each
  // step writes its values in place (where each edge's and each diagonal
  // entry is), the same matrix setFromTriplets would build.
  Eigen::SparseMatrix<double> A(n, n);
  std::vector<ptrdiff_t> edge_entry(edges.size(), -1), diag_entry(size_t(n), -1);
  for (int step = 0; step <= stretch_steps; ++step) {
    if (step > 0) {
      // Per-face L2 stretch of the map from (u, v) to the reference triangle
      // (Sander et al. 2001), per-vertex stretch as the face RMS, and the
      // reweighting w(i, j) /= stretch(j).
      std::fill(vertex_stretch.begin(), vertex_stretch.end(), 0.0);
      std::fill(vertex_faces.begin(), vertex_faces.end(), 0u);
      for (uint32_t f = 0; f < nf; ++f) {
        const uint32_t w0 = d.corner_wedge[3 * f], w1 = d.corner_wedge[3 * f + 1], w2 = d.corner_wedge[3 * f + 2];
        const double s1 = uv[2 * w0], t1 = uv[2 * w0 + 1], s2 = uv[2 * w1], t2 = uv[2 * w1 + 1];
        const double s3 = uv[2 * w2], t3 = uv[2 * w2 + 1];
        const double area2 = (s2 - s1) * (t3 - t1) - (s3 - s1) * (t2 - t1);
        double sigma2;
        // Corner i of the reference triangle is (ref[2i], ref[2i + 1]).
        const double* ref = face_ref.empty() ? &kEquilateral[0][0] : face_ref[f].data();
        if (area2 <= kDegenerateArea2) {
          sigma2 = 1e12;  // folded or degenerate: as stretched as it gets
        } else {
          double ss[2], st[2];
          for (int c = 0; c < 2; ++c) {
            ss[c] = (ref[c] * (t2 - t3) + ref[2 + c] * (t3 - t1) + ref[4 + c] * (t1 - t2)) / area2;
            st[c] = (ref[c] * (s3 - s2) + ref[2 + c] * (s1 - s3) + ref[4 + c] * (s2 - s1)) / area2;
          }
          sigma2 = 0.5 * (ss[0] * ss[0] + ss[1] * ss[1] + st[0] * st[0] + st[1] * st[1]);
        }
        face_stretch2[f] = sigma2;
        for (uint32_t w : {w0, w1, w2}) {
          vertex_stretch[w] += sigma2;
          ++vertex_faces[w];
        }
      }
      for (uint32_t w = 0; w < nw; ++w) {
        vertex_stretch[w] = std::clamp(std::sqrt(vertex_stretch[w] / std::max(1u, vertex_faces[w])), 1e-6, 1e6);
      }
      // Symmetric: w(i, j) /= (stretch(i) + stretch(j)) / 2, so that every
      // step minimizes a weighted Dirichlet energy (an SPD system).
      for (size_t e = 0; e < edges.size(); ++e) {
        const double sigma = 0.5 * (vertex_stretch[edges[e].first] + vertex_stretch[edges[e].second]);
        weight[e] = std::clamp(weight[e] / sigma, 1e-200, 1e200);
      }
    }
    // Row i: sum_j w(i, j) (x_i - x_j) = 0, boundary values on the right.
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
    std::vector<double> diag(size_t(n), 0.0);
    for (size_t e = 0; e < edges.size(); ++e) {
      const uint32_t i = edges[e].first, j = edges[e].second;
      if (index[i] < 0) continue;
      const double w = weight[e];
      diag[index[i]] += w;
      if (index[j] < 0) {
        rhs(index[i], 0) += w * uv[2 * j];
        rhs(index[i], 1) += w * uv[2 * j + 1];
      }
    }
    if (step == 0) {
      std::vector<Eigen::Triplet<double>> trip;
      trip.reserve(edges.size() + size_t(n));
      for (size_t e = 0; e < edges.size(); ++e) {
        const uint32_t i = edges[e].first, j = edges[e].second;
        if (index[i] >= 0 && index[j] >= 0) trip.emplace_back(index[i], index[j], -weight[e]);
      }
      for (int32_t i = 0; i < n; ++i) trip.emplace_back(i, i, diag[i]);
      A.setFromTriplets(trip.begin(), trip.end());
      for (size_t e = 0; e < edges.size(); ++e) {
        const uint32_t i = edges[e].first, j = edges[e].second;
        if (index[i] >= 0 && index[j] >= 0) edge_entry[e] = &A.coeffRef(index[i], index[j]) - A.valuePtr();
      }
      for (int32_t i = 0; i < n; ++i) diag_entry[size_t(i)] = &A.coeffRef(i, i) - A.valuePtr();
    } else {
      double* values = A.valuePtr();
      for (size_t e = 0; e < edges.size(); ++e) {
        if (edge_entry[e] >= 0) values[edge_entry[e]] = -weight[e];
      }
      for (int32_t i = 0; i < n; ++i) values[diag_entry[size_t(i)]] = diag[size_t(i)];
    }
    if (!analyzed) {
      solver.analyzePattern(A);
      analyzed = true;
    }
    solver.factorize(A);
    if (solver.info() != Eigen::Success) return Internal("parameterization: factorization failed");
    Eigen::MatrixXd x = solver.solve(rhs);
    if (solver.info() != Eigen::Success) return Internal("parameterization: solve failed");
    for (uint32_t w = 0; w < nw; ++w) {
      if (index[w] < 0) continue;
      uv[2 * w] = std::clamp(x(index[w], 0), 0.0, 1.0);
      uv[2 * w + 1] = std::clamp(x(index[w], 1), 0.0, 1.0);
    }
  }
  *uv_out = std::move(uv);
  return Status::Ok();
}

}  // namespace

Status Parameterize(const PatchDisc& d, int stretch_steps, std::vector<double>* uv, SolverOrdering ordering,
                    const std::vector<double>* wedge_xyz) {
  if (!d.is_disc()) return Internal("parameterization: patch is not a disc");
  if (wedge_xyz != nullptr && wedge_xyz->size() != size_t(d.num_wedges()) * 3) {
    return Internal("parameterization: wedge positions do not match the disc");
  }
  using Matrix = Eigen::SparseMatrix<double>;
  if (ordering == SolverOrdering::kNatural) {
    return Solve<Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::NaturalOrdering<int>>>(d, stretch_steps, wedge_xyz,
                                                                                             uv);
  }
  return Solve<Eigen::SimplicialLDLT<Matrix>>(d, stretch_steps, wedge_xyz, uv);
}

}  // namespace splinemesh
