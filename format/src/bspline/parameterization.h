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

// A face whose doubled signed (u, v) area is at most this counts as folded
// or degenerate in the stretch steps; part of the format (spec,
// "Parameterization"). It is far above the rounding of the solves (about
// 1e-16 on the unit square), so that two decoders whose solvers round
// differently classify the same faces: interior wedges whose neighbours all
// lie on one side of the square have exactly zero-area faces, which rounding
// alone puts on either side of a threshold near 0.
constexpr double kDegenerateArea2 = 1e-12;

// The sparse solver's fill-reducing ordering: the reference uses AMD;
// kNatural is a second ordering that rounds differently (for the test that
// conforming decoders agree within the spec's bound).
enum class SolverOrdering { kAmd, kNatural };

// (u, v) per wedge of a disc, 2 values each, in [0, 1]^2. Fails on a patch
// that is not a disc. With `wedge_xyz` (3 per wedge), the stretch steps
// measure each face against its own 3D triangle instead of the equilateral
// one: not the format's map (a decoder has no geometry), for measuring what
// the connectivity-only map costs (EncodeOptions::measure_geometric_map).
Status Parameterize(const PatchDisc& disc, int stretch_steps, std::vector<double>* uv,
                    SolverOrdering ordering = SolverOrdering::kAmd, const std::vector<double>* wedge_xyz = nullptr);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_PARAMETERIZATION_H_
