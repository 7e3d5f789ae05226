// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The spectral compression of Z. Karni and C. Gotsman ("Spectral
// compression of mesh geometry", SIGGRAPH 2000), which the paper compares
// with, as a baseline for `splinemesh compare`:
//  - the vertices are partitioned into patches of about 500 (METIS on the
//    vertex graph, from connectivity alone, so a decoder recomputes them);
//  - per patch, the eigenvectors of the combinatorial Laplacian D - A of
//    its induced graph (dense, Eigen) form an orthonormal basis ordered by
//    frequency; x, y and z are projected on it;
//  - the first ceil(f * n) coefficients of each patch are kept, quantized
//    with step 2^-q of the bounding box's largest side and range coded
//    (adaptive, the project's coder); the rest are dropped.
// Connectivity costs what the tg mode's connectivity and topology sections
// cost (Touma-Gotsman, as Karni and Gotsman assumed). The sweep over f and
// q keeps the points no other point beats in both size and Hausdorff error.
#ifndef SPLINEMESH_CONVERTER_SPECTRAL_H_
#define SPLINEMESH_CONVERTER_SPECTRAL_H_

#include <cstddef>
#include <vector>

#include "splinemesh/splinemesh.h"
#include "splinemesh/status.h"

namespace splinemesh {

struct SpectralPoint {
  double fraction = 0;  // coefficients kept per patch
  int bits = 0;         // quantization step 2^-bits of the largest side
  size_t bytes = 0;     // connectivity + coefficients
  size_t connectivity_bytes = 0;
  double basis_ms = 0;  // partition and eigenvectors (a decoder repeats it)
  Mesh decoded;         // same vertex order and triangles as the input
};

// Every (fraction, bits) combination of the sweep; `patch_vertices` is the
// target patch size.
Result<std::vector<SpectralPoint>> SpectralSweep(const Mesh& mesh, int patch_vertices = 500);

}  // namespace splinemesh

#endif  // SPLINEMESH_CONVERTER_SPECTRAL_H_
