// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Strong index types for the vertex index spaces the codec moves between
// (after Draco's IndexType and IndexTypeVector, draco/core/draco_index_type.h):
//
//   InputVertex   a vertex of the mesh the caller gave (EncodedMesh::vertex_map's values)
//   WeldedVertex  a distinct position (Layout::num_welded of them; positions are indexed by it)
//   TgVertex      a vertex of the closed manifold the TG coder conquers (copies and dummies)
//   Wedge         a corner group of one patch disc (a vertex copy on either side of a cut)
//   OutputVertex  a decoded vertex (Mesh::positions / 3 of them)
//
// An Index<Tag> converts from and to uint32_t only explicitly, and an
// IndexMap<From, To> is a vector indexed by one space holding indices of
// another, so that `layout.welded_of[TgVertex(v)]` is a WeldedVertex and
// mixing up two spaces where they meet does not compile. Plain arrays of ids
// inside one stage (faces, corners) stay uint32_t.
#ifndef SPLINEMESH_CORE_INDEX_H_
#define SPLINEMESH_CORE_INDEX_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mesh_util.h"

namespace splinemesh {

template <typename Tag>
class Index {
 public:
  constexpr Index() = default;
  constexpr explicit Index(uint32_t v) : v_(v) {}
  static constexpr Index Invalid() { return Index(kInvalidId); }

  constexpr uint32_t value() const { return v_; }
  constexpr bool valid() const { return v_ != kInvalidId; }

  constexpr bool operator==(Index o) const { return v_ == o.v_; }
  constexpr bool operator!=(Index o) const { return v_ != o.v_; }
  constexpr bool operator<(Index o) const { return v_ < o.v_; }
  constexpr bool operator<=(Index o) const { return v_ <= o.v_; }
  constexpr bool operator>(Index o) const { return v_ > o.v_; }
  constexpr bool operator>=(Index o) const { return v_ >= o.v_; }
  Index& operator++() {
    ++v_;
    return *this;
  }
  // An offset within one space (a copy of a welded vertex, say).
  constexpr Index operator+(uint32_t k) const { return Index(v_ + k); }
  constexpr uint32_t operator-(Index o) const { return v_ - o.v_; }

 private:
  uint32_t v_ = kInvalidId;
};

using InputVertex = Index<struct InputVertexTag>;
using WeldedVertex = Index<struct WeldedVertexTag>;
using TgVertex = Index<struct TgVertexTag>;
using Wedge = Index<struct WedgeTag>;
using OutputVertex = Index<struct OutputVertexTag>;

// A vector indexed by `From`, holding `To` (an Index of another space).
template <typename From, typename To>
class IndexMap {
 public:
  IndexMap() = default;
  explicit IndexMap(size_t n, To fill = To::Invalid()) : v_(n, fill) {}

  To& operator[](From i) { return v_[i.value()]; }
  const To& operator[](From i) const { return v_[i.value()]; }

  size_t size() const { return v_.size(); }
  bool empty() const { return v_.empty(); }
  void assign(size_t n, To fill) { v_.assign(n, fill); }
  void resize(size_t n, To fill = To::Invalid()) { v_.resize(n, fill); }
  void clear() { v_.clear(); }
  void push_back(To x) { v_.push_back(x); }
  To back() const { return v_.back(); }
  bool operator==(const IndexMap& o) const { return v_ == o.v_; }
  bool operator!=(const IndexMap& o) const { return v_ != o.v_; }

  // Every `From` in order, for range-for loops.
  auto begin() const { return v_.begin(); }
  auto end() const { return v_.end(); }

 private:
  std::vector<To> v_;
};

}  // namespace splinemesh

#endif  // SPLINEMESH_CORE_INDEX_H_
