// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Uniform quantization on an axis-aligned box with one side length for all
// three axes, as the patches section (loose vertices) and the control
// section (corner control points, residual samples) store it: value =
// min[k] + q * range / (2^bits - 1), in binary64 from the binary32 fields.
#ifndef SPLINEMESH_BSPLINE_BOX_H_
#define SPLINEMESH_BSPLINE_BOX_H_

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

namespace splinemesh {

// Bits of a control image sample and of a loose vertex coordinate.
constexpr int kSampleBits = 16;

struct Box {
  float min[3] = {0, 0, 0};
  float range = 0;
  int bits = kSampleBits;

  double Dequantize(int k, int32_t q) const {
    return double(min[k]) + double(q) * (range > 0 ? double(range) / double((1 << bits) - 1) : 0.0);
  }
  int32_t Quantize(int k, double v) const {
    if (range <= 0) return 0;
    const double t = std::floor((v - double(min[k])) * double((1 << bits) - 1) / double(range) + 0.5);
    return int32_t(std::clamp(t, 0.0, double((1 << bits) - 1)));
  }
  // What a decoder accepts: finite, range >= 0, and min + range finite.
  bool Valid() const {
    if (!std::isfinite(range) || range < 0) return false;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(min[k]) || !(std::abs(double(min[k]) + double(range)) <= double(FLT_MAX))) return false;
    }
    return true;
  }
};

// The smallest box (binary32 min and range) holding every (x, y, z) of
// `values`.
inline Box BoxOf(const std::vector<double>& values) {
  Box b;
  if (values.empty()) return b;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = values[k];
  for (size_t i = 0; i < values.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], values[i]);
    hi[i % 3] = std::max(hi[i % 3], values[i]);
  }
  double range = 0;
  for (int k = 0; k < 3; ++k) {
    b.min[k] = float(lo[k]);
    // The float min may round up; widen so that every value is inside.
    if (double(b.min[k]) > lo[k]) b.min[k] = std::nextafter(b.min[k], -FLT_MAX);
    range = std::max(range, hi[k] - double(b.min[k]));
  }
  b.range = float(range);
  if (double(b.range) < range) b.range = std::nextafter(b.range, FLT_MAX);
  return b;
}

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_BOX_H_
