// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Integer arithmetic that exact predictions share (the refinement section's
// lattice predictors and the attributes section): the spec's rmean.
#ifndef SPLINEMESH_CORE_INT_MATH_H_
#define SPLINEMESH_CORE_INT_MATH_H_

#include <cstdint>

namespace splinemesh {

// The mean of `n` > 0 integers summing to `sum`, rounded half up:
// floor((2 sum + n) / (2 n)).
inline int64_t RoundedMean(int64_t sum, int64_t n) {
  const int64_t a = 2 * sum + n, b = 2 * n;
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// floor(a / b) for b > 0.
inline int64_t FloorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace splinemesh

#endif  // SPLINEMESH_CORE_INT_MATH_H_
