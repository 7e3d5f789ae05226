// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/control_image.h"

#include <algorithm>
#include <cmath>

#include "bspline/box.h"

namespace splinemesh {

GridLayout MakeLayout(uint32_t patches, uint32_t n) {
  GridLayout g;
  g.n = n;
  g.cell = n + 2 * kGutter;
  g.columns = std::max<uint32_t>(1, uint32_t(std::ceil(std::sqrt(double(patches)))));
  g.rows = std::max<uint32_t>(1, (patches + g.columns - 1) / g.columns);
  return g;
}

std::vector<int32_t> ToImage(const GridLayout& g, const std::vector<std::vector<int32_t>>& grids) {
  const uint32_t W = g.width(), H = g.height();
  const size_t plane = size_t(W) * H;
  std::vector<int32_t> img(plane * 3, 1 << (kSampleBits - 1));
  for (size_t p = 0; p < grids.size(); ++p) {
    const uint32_t x0 = uint32_t(p % g.columns) * g.cell, y0 = uint32_t(p / g.columns) * g.cell;
    for (uint32_t y = 0; y < g.cell; ++y) {
      for (uint32_t x = 0; x < g.cell; ++x) {
        const int i = std::clamp(int(x) - kGutter, 0, int(g.n) - 1);
        const int j = std::clamp(int(y) - kGutter, 0, int(g.n) - 1);
        for (int c = 0; c < 3; ++c) {
          img[c * plane + size_t(y0 + y) * W + x0 + x] = grids[p][3 * (size_t(j) * g.n + i) + c];
        }
      }
    }
  }
  return img;
}

std::vector<int32_t> FromImage(const GridLayout& g, const std::vector<int32_t>& img, uint32_t p) {
  const uint32_t W = g.width();
  const size_t plane = size_t(W) * g.height();
  std::vector<int32_t> grid(size_t(g.n) * g.n * 3);
  const uint32_t x0 = (p % g.columns) * g.cell + kGutter, y0 = (p / g.columns) * g.cell + kGutter;
  for (uint32_t j = 0; j < g.n; ++j) {
    for (uint32_t i = 0; i < g.n; ++i) {
      for (int c = 0; c < 3; ++c) grid[3 * (size_t(j) * g.n + i) + c] = img[c * plane + size_t(y0 + j) * W + x0 + i];
    }
  }
  return grid;
}

}  // namespace splinemesh
