// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Disjoint sets over 0..n-1 with path halving. The smaller id of two joined
// sets becomes the root, so roots do not depend on the order of unions.
#ifndef SPLINEMESH_CORE_UNION_FIND_H_
#define SPLINEMESH_CORE_UNION_FIND_H_

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace splinemesh {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t Find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void Union(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;
  }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace splinemesh

#endif  // SPLINEMESH_CORE_UNION_FIND_H_
