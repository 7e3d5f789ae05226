// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

namespace splinemesh {

int BSplineBasis::Evaluate(double t, double* N) const {
  // Knots: p + 1 zeros, n - p - 1 interior knots k / (n - p), p + 1 ones.
  const int segments = n - p;
  t = std::clamp(t, 0.0, 1.0);
  int s = int(std::floor(t * segments));
  if (s >= segments) s = segments - 1;
  const int span = s + p;  // knot span index in the clamped knot vector
  auto knot = [&](int i) -> double {
    if (i <= p) return 0.0;
    if (i >= n) return 1.0;
    return double(i - p) / double(segments);
  };
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  N[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - knot(span + 1 - j);
    right[j] = knot(span + j) - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double denom = right[r + 1] + left[j - r];
      const double temp = denom != 0.0 ? N[r] / denom : 0.0;
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
  return span - p;
}

void EvaluateSurface(const BSplineBasis& b, const double* P, double u, double v, double out[3]) {
  double Nu[kMaxDegree + 1], Nv[kMaxDegree + 1];
  const int iu = b.Evaluate(u, Nu), iv = b.Evaluate(v, Nv);
  out[0] = out[1] = out[2] = 0.0;
  for (int j = 0; j <= b.p; ++j) {
    double row[3] = {0, 0, 0};
    const double* base = P + 3 * (size_t(iv + j) * b.n + iu);
    for (int i = 0; i <= b.p; ++i) {
      row[0] += Nu[i] * base[3 * i];
      row[1] += Nu[i] * base[3 * i + 1];
      row[2] += Nu[i] * base[3 * i + 2];
    }
    out[0] += Nv[j] * row[0];
    out[1] += Nv[j] * row[1];
    out[2] += Nv[j] * row[2];
  }
}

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

}  // namespace splinemesh
