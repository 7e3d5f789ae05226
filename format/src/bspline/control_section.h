// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The control section of a bspline stream (spec/README.md, "Control
// section"): the quantization of the control points, the corner control
// points, the layer table and the JPEG 2000 codestream of the control image.
//
//   u8 flags (1, 1.8: compact codestream; 3, 1.9: bare) | u8 gutter | [compact: u8 layers | u8 levels] |
//   f32 min x y z | f32 range | f32 residual range |
//   u8 corner bits | varint corner bytes | corners | varint layers |
//   varint layer end (codestream bytes up to the end of layer k) x layers |
//   codestream
//
// Each patch's control grid is the bilinear surface through its four corner
// control points (corner bits on the box) plus a residual grid (kSampleBits
// on a box centred on zero, of side `residual range`) stored in the image.
#ifndef SPLINEMESH_BSPLINE_CONTROL_SECTION_H_
#define SPLINEMESH_BSPLINE_CONTROL_SECTION_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bspline/box.h"
#include "container/byte_io.h"
#include "splinemesh/status.h"

namespace splinemesh {

constexpr uint32_t kMaxLayers = 16;  // JPEG 2000 quality layers
// The stream minor version from which the control section may leave the
// codestream's SOC, SIZ and COD out (flags bit 0; every 1.8 encoder does).
constexpr int kCompactCodestreamMinor = 8;
// The minor version from which it may also leave out QCD, SOT and SOD, so
// that the codestream starts with its first packet (flags 3; every 1.9
// encoder does).
constexpr int kBareCodestreamMinor = 9;
constexpr uint8_t kMaxLevels = 32;  // JPEG 2000 decomposition levels

struct ControlHeader {
  Box box;                       // of every control point; box.bits: the corners' precision
  float residual_range = 0;      // side of the residual box
  std::vector<uint8_t> corners;  // range-coded corner control points (EncodeCorners)
  std::vector<uint32_t> layer_end;
  // Stream 1.8, flags bit 0: the codestream leaves out SOC, SIZ and COD
  // (J2kMainHeader of the image's shape, `coded_layers` and `levels`).
  bool compact = false;
  // Stream 1.9, flags 3 (compact too): it also leaves out QCD, SOT and SOD
  // (J2kBareHeader).
  bool bare = false;
  uint8_t coded_layers = 0, levels = 0;

  // The residual samples' box: centred on zero, kSampleBits.
  Box ResidualBox() const;

  // flags, gutter, box, residual range, corner bits.
  static constexpr size_t kFixedBytes = 2 + 4 * 4 + 4 + 1 + 2;  // with a compact codestream's two bytes
  // An upper bound on the bytes before the codestream with `corner_bytes`
  // of corners and `layers` layers (whatever the layer ends are).
  static size_t MaxBytes(size_t corner_bytes, size_t layers);

  void Write(ByteWriter* w) const;
  // Checks every field (flags, gutter, boxes, corner precision, a layer
  // table of at most kMaxLayers non-decreasing ends up to 2^31) and leaves
  // `r` at the codestream. `minor`: the stream's (a compact codestream
  // needs 1.8, a bare one 1.9). Safe on untrusted input.
  Status Read(ByteReader* r, int minor);
};

// Corner control points of every patch: 12 values (corners (0,0), (n-1,0),
// (0,n-1), (n-1,n-1), x y z each) quantized to `bits`. Each is coded as the
// difference to a prediction (the same coordinate of the patch's previous
// corner, or of the previous patch's first corner; 0 for the very first),
// zigzag-mapped, with one adaptive integer model per coordinate.
std::vector<uint8_t> EncodeCorners(const std::vector<std::vector<int32_t>>& q, int bits);
// Fails (kCorrupt) on a value outside 0 .. 2^bits - 1 or a payload that does
// not end where the corners do. Safe on untrusted input.
Status DecodeCorners(const std::vector<uint8_t>& payload, uint32_t num_patches, int bits,
                     std::vector<std::vector<int32_t>>* q);

// Per patch, the 12 corner values of `q` dequantized on `box`.
std::vector<std::vector<double>> DequantizeCorners(const std::vector<std::vector<int32_t>>& q, const Box& box);

// The encoder's half: every patch's fitted control grid (n * n * 3 doubles)
// split into quantized corners (`corner_bits` on the box of all control
// points) and a residual grid against the bilinear surface through the
// decoded corners (kSampleBits on a box centred on zero). The residual
// absorbs the corners' quantization error, so coarse corners cost little
// precision.
struct ControlQuantization {
  Box box;                                       // bits = corner_bits
  Box rbox;                                      // residuals
  std::vector<std::vector<int32_t>> corner_q;    // per patch, 12
  std::vector<std::vector<double>> corner_d;     // per patch, 12, as decoded
  std::vector<std::vector<int32_t>> grids;       // per patch, n * n * 3 residual samples
};
ControlQuantization QuantizeControl(const std::vector<std::vector<double>>& control, uint32_t n, int corner_bits);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_CONTROL_SECTION_H_
