// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Parameterization of a disc patch from its connectivity alone, so that the
// decoder computes the same (u, v) as the encoder (paper section 2.2).
//
// The boundary loop goes to the unit square: the loop starts at its wedge of
// lowest TG vertex id; four of its wedges (near the quarter points, see
// Parameterize) go to the corners (0,0), (1,0), (1,1), (0,1), and the wedges between two
// corners are spaced evenly along that side. The interior is Tutte's
// barycentric embedding (W. T. Tutte, "How to draw a graph", 1963), then a
// fixed number of stretch-reducing steps (after S. Yoshizawa, A. Belyaev
// and H.-P. Seidel, "A fast and simple stretch-minimizing mesh
// parameterization", 2004) under the paper's assumption that every triangle
// is equilateral in 3D: each step divides the weight of edge (i, j) by the
// mean stretch at i and j (a symmetric variant of their w_ij / sigma_j, so
// that every step is an SPD solve) and solves again.
#ifndef SPLINEMESH_BSPLINE_PARAMETERIZATION_H_
#define SPLINEMESH_BSPLINE_PARAMETERIZATION_H_

#include <vector>

#include "bspline/patch_disc.h"
#include "connectivity/surface.h"
#include "splinemesh/status.h"

namespace splinemesh {

// Steps after Tutte's map; part of the format.
constexpr int kStretchSteps = 2;

// (u, v) per wedge of a disc, 2 values each, in [0, 1]^2. Fails on a patch
// that is not a disc.
Status Parameterize(const PatchDisc& disc, int stretch_steps, std::vector<double>* uv);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_PARAMETERIZATION_H_
