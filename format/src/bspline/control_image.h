// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The control image of a bspline stream: every patch's n x n grid of
// (residual) control points laid out as one cell of a grid of cells, three
// planes (x, y, z) of kSampleBits-bit samples, each cell with a gutter of
// replicated samples so that the wavelet of one patch bleeds less into its
// neighbours. JPEG 2000 (bspline/j2k.h) codes the image.
#ifndef SPLINEMESH_BSPLINE_CONTROL_IMAGE_H_
#define SPLINEMESH_BSPLINE_CONTROL_IMAGE_H_

#include <cstdint>
#include <vector>

namespace splinemesh {

constexpr int kGutter = 2;  // replicated samples around each patch's grid

struct GridLayout {
  uint32_t n = 0, cell = 0, columns = 0, rows = 0;
  uint32_t width() const { return columns * cell; }
  uint32_t height() const { return rows * cell; }
};

// Cells of n + 2 * kGutter samples, ceil(sqrt(patches)) columns.
GridLayout MakeLayout(uint32_t patches, uint32_t n);

// Control grids (n * n * 3 quantized values per patch, row j then column
// i, x y z) into three planes of width * height samples.
std::vector<int32_t> ToImage(const GridLayout& g, const std::vector<std::vector<int32_t>>& grids);

// Patch p's grid back out of an image.
std::vector<int32_t> FromImage(const GridLayout& g, const std::vector<int32_t>& img, uint32_t p);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_CONTROL_IMAGE_H_
