// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Tensor-product B-spline surfaces on [0, 1]^2 with n x n control points,
// degree p, uniform clamped knots (L. Piegl and W. Tiller, "The NURBS
// Book", 1997, algorithms A2.1 and A2.2), and their least-squares fit.
#ifndef SPLINEMESH_BSPLINE_SURFACE_FIT_H_
#define SPLINEMESH_BSPLINE_SURFACE_FIT_H_

#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

constexpr int kMaxDegree = 5;

struct BSplineBasis {
  int n = 0;  // control points per direction
  int p = 0;  // degree
  // The first non-zero basis function at t and the p + 1 values from it.
  int Evaluate(double t, double* values) const;
  // The same, with the p + 1 first derivatives (Piegl and Tiller, A2.3 for
  // the first derivative: p / (t[i+p] - t[i]) N[i,p-1] - p / (t[i+p+1] -
  // t[i+1]) N[i+1,p-1], a term with a zero knot difference taken as 0).
  int EvaluateWithDerivative(double t, double* values, double* derivatives) const;
};

// Control points: n * n, row v-major: index (j * n + i) for u index i, v
// index j; 3 doubles each.
void EvaluateSurface(const BSplineBasis& b, const double* control, double u, double v, double out[3]);

// The surface's partial derivatives cross product, S_u x S_v, at (u, v).
void EvaluateSurfaceNormal(const BSplineBasis& b, const double* control, double u, double v, double out[3]);

// Least-squares fit of samples xyz (3 per sample) at uv (2 per sample),
// plus `smoothing` times the summed squared second differences of the
// control grid (which also fixes control points no sample reaches).
Status FitSurface(const BSplineBasis& b, const std::vector<double>& uv, const std::vector<double>& xyz,
                  double smoothing, std::vector<double>* control);

// The paper's route: the mesh, as a piecewise linear map of its (u, v)
// triangles (`triangles`: 3 sample indices each), is resampled on an m x m
// regular grid of the parameter square, and the grid is fitted by the
// cross-sectional method (Piegl and Tiller, section 9.4.5: a least-squares
// curve fit of every row, then of every column of the row results). Grid
// points no triangle covers (rounding at the border) take the nearest
// covered one in their row or column.
Status FitSurfaceResampled(const BSplineBasis& b, const std::vector<double>& uv, const std::vector<double>& xyz,
                           const std::vector<uint32_t>& triangles, int m, std::vector<double>* control);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_SURFACE_FIT_H_
