// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// JPEG 2000 coding of control-point images through OpenJPEG: one tile,
// layer-progressive (LRCP), irreversible 9/7 wavelet, several quality
// layers. The stored codestream has no EOC marker and its tile-part length
// (Psot) is 0, so that any prefix ending at a layer boundary, with an EOC
// appended, is a valid codestream of that many layers.
#ifndef SPLINEMESH_BSPLINE_J2K_H_
#define SPLINEMESH_BSPLINE_J2K_H_

#include <cstdint>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

struct ImageShape {
  uint32_t width = 0, height = 0, components = 0;
  int precision = 16;  // bits per unsigned sample
};

struct J2kStream {
  std::vector<uint8_t> bytes;      // main header, SOT, packets; no EOC
  std::vector<uint32_t> layer_end; // bytes of the prefix holding layers 0..k
  // Per layer end, the index of the byte target it ends: a target whose
  // boundary could not be matched merges its layer into the next, so there
  // may be fewer ends than targets; the last is always the last target.
  std::vector<size_t> layer_target;
};

// `samples`: components planar, each width x height row-major, values in
// [0, 2^precision). `layer_bytes`: increasing cumulative byte targets, one
// per layer (the codec meets them approximately, from below).
Result<J2kStream> EncodeJ2k(const std::vector<int32_t>& samples, const ImageShape& shape,
                            const std::vector<uint32_t>& layer_bytes, int resolutions);

// kCorrupt unless the codestream starts with SOC and a SIZ marker of
// `expected`'s size, components and unsigned precision, without
// subsampling, in one tile: checked before OpenJPEG reads anything, so
// that a hostile header cannot make it allocate for a larger image or for
// many tiles.
Status CheckJ2kHeader(const uint8_t* data, size_t size, const ImageShape& expected);

// Decodes a prefix (`size` bytes, ending at a layer boundary) of a stream
// written by EncodeJ2k. Safe on untrusted input: CheckJ2kHeader first, then
// OpenJPEG's errors become a kCorrupt status.
Result<std::vector<int32_t>> DecodeJ2k(const uint8_t* data, size_t size, const ImageShape& expected);

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_J2K_H_
