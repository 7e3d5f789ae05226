// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/surface_fit.h"

#include <algorithm>
#include <cmath>

namespace splinemesh {

namespace {

// Knots: p + 1 zeros, n - p - 1 interior knots k / (n - p), p + 1 ones.
double Knot(int n, int p, int i) {
  if (i <= p) return 0.0;
  if (i >= n) return 1.0;
  return double(i - p) / double(n - p);
}

// The knot span of t (clamped to [0, 1]) and the degree-`degree` basis
// functions that are non-zero on it (Piegl and Tiller, A2.2), over the
// knots of degree p: N[0..degree] are N[span-degree .. span, degree].
int SpanBasis(int n, int p, int degree, double t, double* N) {
  const int segments = n - p;
  t = std::clamp(t, 0.0, 1.0);
  int s = int(std::floor(t * segments));
  if (s >= segments) s = segments - 1;
  const int span = s + p;  // knot span index in the clamped knot vector
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  N[0] = 1.0;
  for (int j = 1; j <= degree; ++j) {
    left[j] = t - Knot(n, p, span + 1 - j);
    right[j] = Knot(n, p, span + j) - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double denom = right[r + 1] + left[j - r];
      const double temp = denom != 0.0 ? N[r] / denom : 0.0;
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
  return span;
}

}  // namespace

int BSplineBasis::Evaluate(double t, double* N) const { return SpanBasis(n, p, p, t, N) - p; }

int BSplineBasis::EvaluateWithDerivative(double t, double* N, double* dN) const {
  const int span = SpanBasis(n, p, p, t, N);
  double low[kMaxDegree + 1] = {0};  // N[span-p+1 .. span, p-1]
  if (p > 0) SpanBasis(n, p, p - 1, t, low);
  for (int r = 0; r <= p; ++r) {
    const int i = span - p + r;
    double d = 0.0;
    if (p > 0 && r >= 1) {
      const double k = Knot(n, p, i + p) - Knot(n, p, i);
      if (k != 0.0) d += low[r - 1] / k;
    }
    if (p > 0 && r < p) {
      const double k = Knot(n, p, i + p + 1) - Knot(n, p, i + 1);
      if (k != 0.0) d -= low[r] / k;
    }
    dN[r] = double(p) * d;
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

void EvaluateSurfaceNormal(const BSplineBasis& b, const double* P, double u, double v, double out[3]) {
  double Nu[kMaxDegree + 1], Nv[kMaxDegree + 1], dNu[kMaxDegree + 1], dNv[kMaxDegree + 1];
  const int iu = b.EvaluateWithDerivative(u, Nu, dNu), iv = b.EvaluateWithDerivative(v, Nv, dNv);
  double su[3] = {0, 0, 0}, sv[3] = {0, 0, 0};
  for (int j = 0; j <= b.p; ++j) {
    const double* base = P + 3 * (size_t(iv + j) * b.n + iu);
    for (int i = 0; i <= b.p; ++i) {
      for (int c = 0; c < 3; ++c) {
        su[c] += (dNu[i] * Nv[j]) * base[3 * i + c];
        sv[c] += (Nu[i] * dNv[j]) * base[3 * i + c];
      }
    }
  }
  out[0] = su[1] * sv[2] - su[2] * sv[1];
  out[1] = su[2] * sv[0] - su[0] * sv[2];
  out[2] = su[0] * sv[1] - su[1] * sv[0];
}

}  // namespace splinemesh
