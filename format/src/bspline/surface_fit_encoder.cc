// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The encoder half of surface_fit.h: the least-squares fits (not in the
// decoder-only library, which evaluates surfaces only).
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

#include "bspline/surface_fit.h"

namespace splinemesh {

Status FitSurface(const BSplineBasis& b, const std::vector<double>& uv, const std::vector<double>& xyz,
                  double smoothing, std::vector<double>* control) {
  const int n = b.n, p = b.p;
  const int m = n * n;
  const size_t samples = uv.size() / 2;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(samples * size_t((p + 1) * (p + 1)) * size_t((p + 1) * (p + 1)) + size_t(m) * 25);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 3);
  double Nu[kMaxDegree + 1], Nv[kMaxDegree + 1];
  int idx[(kMaxDegree + 1) * (kMaxDegree + 1)];
  double val[(kMaxDegree + 1) * (kMaxDegree + 1)];
  for (size_t s = 0; s < samples; ++s) {
    const int iu = b.Evaluate(uv[2 * s], Nu), iv = b.Evaluate(uv[2 * s + 1], Nv);
    int k = 0;
    for (int j = 0; j <= p; ++j) {
      for (int i = 0; i <= p; ++i, ++k) {
        idx[k] = (iv + j) * n + iu + i;
        val[k] = Nu[i] * Nv[j];
      }
    }
    for (int a = 0; a < k; ++a) {
      for (int c = 0; c < 3; ++c) rhs(idx[a], c) += val[a] * xyz[3 * s + c];
      for (int bb = 0; bb < k; ++bb) trip.emplace_back(idx[a], idx[bb], val[a] * val[bb]);
    }
  }
  // Second differences along u, along v, and mixed.
  auto add_stencil = [&](const int* ids, const double* w, int count) {
    for (int a = 0; a < count; ++a) {
      for (int c = 0; c < count; ++c) trip.emplace_back(ids[a], ids[c], smoothing * w[a] * w[c]);
    }
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i + 2 < n) {
        const int ids[3] = {j * n + i, j * n + i + 1, j * n + i + 2};
        const double w[3] = {1, -2, 1};
        add_stencil(ids, w, 3);
      }
      if (j + 2 < n) {
        const int ids[3] = {j * n + i, (j + 1) * n + i, (j + 2) * n + i};
        const double w[3] = {1, -2, 1};
        add_stencil(ids, w, 3);
      }
      if (i + 1 < n && j + 1 < n) {
        const int ids[4] = {j * n + i, j * n + i + 1, (j + 1) * n + i, (j + 1) * n + i + 1};
        const double w[4] = {1.41421356, -1.41421356, -1.41421356, 1.41421356};
        add_stencil(ids, w, 4);
      }
    }
  }
  // A tiny ridge keeps the system definite when a patch has almost no samples.
  for (int i = 0; i < m; ++i) trip.emplace_back(i, i, 1e-12);
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return Internal("B-spline fit: factorization failed");
  Eigen::MatrixXd x = solver.solve(rhs);
  control->resize(size_t(m) * 3);
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < 3; ++c) (*control)[3 * size_t(i) + c] = x(i, c);
  }
  return Status::Ok();
}

Status FitSurfaceResampled(const BSplineBasis& b, const std::vector<double>& uv, const std::vector<double>& xyz,
                           const std::vector<uint32_t>& triangles, int m, std::vector<double>* control) {
  const int n = b.n;
  if (m < n) return InvalidArgument("resampled fit: fewer samples than control points per side");
  // Rasterize the (u, v) triangles onto the grid.
  std::vector<double> grid(size_t(m) * m * 3, 0.0);
  std::vector<uint8_t> hit(size_t(m) * m, 0);
  const double scale = double(m - 1);
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const uint32_t a = triangles[t], c1 = triangles[t + 1], c2 = triangles[t + 2];
    const double ax = uv[2 * a] * scale, ay = uv[2 * a + 1] * scale;
    const double bx = uv[2 * c1] * scale, by = uv[2 * c1 + 1] * scale;
    const double cx = uv[2 * c2] * scale, cy = uv[2 * c2 + 1] * scale;
    const double det = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    if (!(std::abs(det) > 1e-300)) continue;
    const int x0 = std::max(0, int(std::floor(std::min({ax, bx, cx})))), x1 = std::min(m - 1, int(std::ceil(std::max({ax, bx, cx}))));
    const int y0 = std::max(0, int(std::floor(std::min({ay, by, cy})))), y1 = std::min(m - 1, int(std::ceil(std::max({ay, by, cy}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const size_t g = size_t(y) * m + x;
        if (hit[g]) continue;
        const double l1 = ((x - ax) * (cy - ay) - (cx - ax) * (y - ay)) / det;
        const double l2 = ((bx - ax) * (y - ay) - (x - ax) * (by - ay)) / det;
        const double l0 = 1 - l1 - l2;
        constexpr double kEps = -1e-9;
        if (l0 < kEps || l1 < kEps || l2 < kEps) continue;
        for (int k = 0; k < 3; ++k) grid[3 * g + k] = l0 * xyz[3 * a + k] + l1 * xyz[3 * c1 + k] + l2 * xyz[3 * c2 + k];
        hit[g] = 1;
      }
    }
  }
  // Holes (grid points on no triangle): nearest hit along the row, then the
  // column.
  for (int pass = 0; pass < 2; ++pass) {
    for (int line = 0; line < m; ++line) {
      for (int i = 0; i < m; ++i) {
        const size_t g = pass == 0 ? size_t(line) * m + i : size_t(i) * m + line;
        if (hit[g]) continue;
        for (int off = 1; off < m; ++off) {
          bool found = false;
          for (int j : {i - off, i + off}) {
            if (j < 0 || j >= m) continue;
            const size_t h = pass == 0 ? size_t(line) * m + j : size_t(j) * m + line;
            if (hit[h] == 1) {
              for (int k = 0; k < 3; ++k) grid[3 * g + k] = grid[3 * h + k];
              found = true;
              break;
            }
          }
          if (found) {
            hit[g] = 2;
            break;
          }
        }
      }
    }
    for (auto& h : hit) h = h ? 1 : 0;
  }
  // Curve least squares on the m samples t_a = a / (m - 1): (N^T N) P = N^T Q.
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(m, n);
  double vals[kMaxDegree + 1];
  for (int a = 0; a < m; ++a) {
    const int first = b.Evaluate(double(a) / double(m - 1), vals);
    for (int i = 0; i <= b.p; ++i) N(a, first + i) = vals[i];
  }
  const Eigen::MatrixXd NtN = N.transpose() * N + 1e-12 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::LDLT<Eigen::MatrixXd> curve(NtN);
  // Rows: for every v sample, fit over u: R (n x m per coordinate).
  std::vector<Eigen::MatrixXd> R(3, Eigen::MatrixXd(n, m));
  for (int c = 0; c < 3; ++c) {
    Eigen::MatrixXd Q(m, m);  // Q(a, row) = grid at u sample a of v row `row`
    for (int row = 0; row < m; ++row) {
      for (int a = 0; a < m; ++a) Q(a, row) = grid[3 * (size_t(row) * m + a) + c];
    }
    R[c] = curve.solve(N.transpose() * Q);  // n x m: control point i of row `row`
  }
  control->assign(size_t(n) * n * 3, 0.0);
  for (int c = 0; c < 3; ++c) {
    // Columns: for every u control index i, fit R(i, .) over v.
    const Eigen::MatrixXd P = curve.solve(N.transpose() * R[c].transpose());  // n (v) x n (u)
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) (*control)[3 * (size_t(j) * n + i) + c] = P(j, i);
    }
  }
  return Status::Ok();
}

}  // namespace splinemesh
