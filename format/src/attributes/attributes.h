// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The attributes section (stream 1.3, section id 8): every vertex attribute
// other than the position, one value per decoded vertex, in decoded order.
// Each attribute becomes integer symbols (integers as they are, floats
// quantized on their box or kept as their bit patterns, normals and
// tangents on an octahedral grid), predicted from the vertices decoded
// before it over the decoded faces and range coded. Most predictions depend
// on the connectivity only, so the attribute decodes the same in every mode
// and every prefix of a bspline stream that holds a control layer. The
// exceptions read the geometry: in mode tg the exact positions; in mode
// bspline the patches' (u, v) maps (connectivity only) and the first control
// layer's surface normals, which every prefix holds, so they too decode the
// same in every prefix. Those two (predictors 6 and 7) read floating-point
// results another decoder need not reproduce bit for bit; the encoder uses
// them only when asked (EncodeOptions::attribute_predictors).
#ifndef SPLINEMESH_ATTRIBUTES_ATTRIBUTES_H_
#define SPLINEMESH_ATTRIBUTES_ATTRIBUTES_H_

#include <cstdint>
#include <vector>

#include "container/byte_io.h"
#include "splinemesh/splinemesh.h"

namespace splinemesh {

constexpr uint32_t kMaxAttributes = 64;

// How a vertex's symbols are predicted from the vertices before it.
enum class AttributePredictor : uint8_t {
  kDelta = 0,          // the latest decoded neighbour (or the previous vertex)
  kParallelogram = 1,  // the mean over the decoded parallelograms; else kDelta
  kGeometric = 2,      // octahedral normals of mode tg: the decoded faces' normal; else kDelta
  kTexcoord = 3,       // texture coordinates of mode tg: a decoded triangle's map; else kParallelogram
  kTangent = 4,        // tangents of mode tg: from positions and an earlier texture coordinate; else kDelta
  kTangentNormal = 5,  // the same, orthogonal to an earlier normal attribute (stream 1.4); else kDelta
  kSurfaceNormal = 6,  // octahedral normals of mode bspline: the surfaces' normal (stream 1.5); else kDelta
  kParamTexcoord = 7,  // texture coordinates of mode bspline: kTexcoord's map from the patch's (u, v) (1.5)
  kNumPredictors = 8,
};
// With this bit set on top of a predictor, a vertex that is not the first
// decoded copy of its position (a seam or soup copy) is predicted as the
// copy before it.
constexpr uint8_t kPredictCopiesFlag = 0x80;
const char* AttributePredictorName(uint8_t p);

// One attribute's entry in the section header.
struct AttributeHeader {
  AttributeKind kind = AttributeKind::kGeneric;
  ComponentType type = ComponentType::kFloat;
  bool normalized = false;
  bool unit_sum = false;         // quantized weights: the largest component is 1 minus the others
  int components = 1;
  int bits = 0;                  // float: 0 exact, else quantization / octahedral bits
  uint8_t predictor = 0;
  uint8_t ref = 0;               // kTangent(Normal): the texture coordinate attribute (an earlier one) it uses
  uint8_t normal_ref = 0;        // kTangentNormal: the normal attribute (an earlier one) it uses
  float min[4] = {0, 0, 0, 0};   // quantized floats (not octahedral): the box
  float range = 0;
  uint64_t size = 0;             // payload bytes

  // Symbol components: octahedral normals 2, tangents 3 (octahedral + sign),
  // else `components`.
  int symbols() const;
  bool octahedral() const;
  bool quantized() const { return type == ComponentType::kFloat && bits > 0 && !octahedral(); }
  // Its entry in the section header.
  size_t EntryBytes() const {
    return 6 + ((predictor & 0x7F) == 4 ? 1 : (predictor & 0x7F) == 5 ? 2 : 0) +
           (quantized() ? 4 * size_t(components) + 4 : 0) + VarintSize(size);
  }
};

struct AttributesHeader {
  std::vector<AttributeHeader> attributes;
  void Write(ByteWriter* w) const;
  // `minor`: the stream's minor version (kTangentNormal needs 4, the
  // surface predictions 5).
  Status Read(ByteReader* r, int minor);
  // The minor version the section needs: 5 with kSurfaceNormal or
  // kParamTexcoord, 4 with kTangentNormal, else 3.
  int MinorVersion() const;
};

// What the predictions may read besides the connectivity and the earlier
// attributes; null where the mode does not have it.
struct AttributeGeometry {
  // Mode tg: the decoded positions (exact in every decoder), 3 per vertex.
  const std::vector<float>* positions = nullptr;
  // Mode bspline: per vertex, its welded vertex's sum of unit surface
  // normals (SurfaceFrames::normals, bspline/reconstruct.h), 3 per vertex.
  const std::vector<double>* surface_normals = nullptr;
  // Mode bspline: per decoded face, per corner, the (u, v) of its patch's
  // map (SurfaceFrames::corner_uv); NaN or absent for faces in no patch.
  const std::vector<double>* corner_uv = nullptr;
};

// Codes `attributes` (one value per vertex of the decoded mesh, in decoded
// order; checked) over the decoded faces `indices`. Sets `minor` to the
// stream minor version the section needs (AttributesHeader::MinorVersion).
// Fills `stats` (one per attribute). kInvalidArgument on a bad attribute.
// `decoded` (optional): what the decoder will make of them. `force`: an
// attribute is coded with the first of these predictors (with or without
// kPredictCopiesFlag) that applies to it, else with the smallest.
// `later_copy[v]`: decoded vertex v is not the first decoded copy of its
// welded vertex. `geometry`: what the geometry gives the predictions.
Status EncodeAttributes(const std::vector<uint32_t>& indices, const std::vector<uint8_t>& later_copy,
                        const AttributeGeometry& geometry,
                        const std::vector<MeshAttribute>& attributes, std::vector<uint8_t>* payload,
                        std::vector<AttributeStats>* stats, int* minor,
                        std::vector<MeshAttribute>* decoded = nullptr, const std::vector<int>& force = {});

// Decodes the section onto `attributes`. Safe on untrusted input. A
// prediction whose input `geometry` lacks is corrupt.
Status DecodeAttributes(ByteReader* r, int minor, const std::vector<uint32_t>& indices,
                        const std::vector<uint8_t>& later_copy, const AttributeGeometry& geometry,
                        std::vector<MeshAttribute>* attributes);

}  // namespace splinemesh

#endif  // SPLINEMESH_ATTRIBUTES_ATTRIBUTES_H_
