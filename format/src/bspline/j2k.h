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
  std::vector<uint8_t> bytes;      // main header (compact: its QCD only; bare: none), SOT, packets; no EOC
  // Compact (stream 1.8): `bytes` leave out SOC, SIZ and COD, which are
  // J2kMainHeader(shape, coded_layers, levels) (held in `header`), and the
  // layer ends count from after them.
  bool compact = false;
  // Bare (stream 1.9, implies compact): `bytes` also leave out QCD, SOT and
  // SOD and start with the first packet; `header` is J2kBareHeader.
  bool bare = false;
  uint32_t coded_layers = 0, levels = 0;  // COD's quality layers and decomposition levels
  std::vector<uint8_t> header;
  std::vector<uint32_t> layer_end; // bytes of the prefix holding layers 0..k
  // Per layer end, the index of the byte target it ends: a target whose
  // boundary could not be matched merges its layer into the next, so there
  // may be fewer ends than targets; the last is always the last target.
  std::vector<size_t> layer_target;
};

// `samples`: components planar, each width x height row-major, values in
// [0, 2^precision). `layer_bytes`: increasing cumulative byte targets, one
// per layer (the codec meets them approximately, from below). The stream
// is bare if OpenJPEG wrote the header J2kBareHeader describes, else
// compact if it wrote J2kMainHeader's, else whole.
Result<J2kStream> EncodeJ2k(const std::vector<int32_t>& samples, const ImageShape& shape,
                            const std::vector<uint32_t>& layer_bytes, int resolutions);

// What a stored codestream leaves out, which the decoder rebuilds.
enum class J2kForm {
  kWhole,
  kCompact,  // SOC, SIZ and COD (J2kMainHeader)
  kBare,     // also QCD, SOT and SOD (J2kBareHeader)
};
// EncodeJ2k in one form; kUnsupported if OpenJPEG wrote another header
// than the form leaves out (EncodeJ2k then tries the next form).
Result<J2kStream> EncodeJ2kAs(const std::vector<int32_t>& samples, const ImageShape& shape,
                              const std::vector<uint32_t>& layer_bytes, int resolutions, J2kForm form);

// kCorrupt unless the codestream starts with SOC and a SIZ marker of
// `expected`'s size, components and unsigned precision, without
// subsampling, in one tile: checked before OpenJPEG reads anything, so
// that a hostile header cannot make it allocate for a larger image or for
// many tiles.
Status CheckJ2kHeader(const uint8_t* data, size_t size, const ImageShape& expected);

// SOC, SIZ and COD as EncodeJ2k writes them (what a compact stream leaves
// out): one tile of the whole image, `shape`'s components unsigned without
// subsampling, LRCP, `layers` quality layers, no component transform,
// `levels` decomposition levels, 64 x 64 code-blocks, the 9/7 wavelet.
std::vector<uint8_t> J2kMainHeader(const ImageShape& shape, uint32_t layers, uint32_t levels);

// QCD as OpenJPEG's encoder writes it for the 9/7 wavelet: 2 guard bits,
// scalar expounded step sizes of 1 / (the norm of each subband's basis
// functions), in the exponent and mantissa of ISO/IEC 15444-1 (spec,
// "JPEG 2000 codestream").
std::vector<uint8_t> J2kQuantization(int precision, uint32_t levels);

// Everything before a bare codestream's first packet: J2kMainHeader, QCD,
// then the one tile-part's SOT (Psot 0) and SOD.
std::vector<uint8_t> J2kBareHeader(const ImageShape& shape, uint32_t layers, uint32_t levels);

// Decodes a prefix (`size` bytes, ending at a layer boundary) of a stream
// written by EncodeJ2k, after `header` (a compact stream's J2kMainHeader, a
// bare one's J2kBareHeader, else empty). Safe on untrusted input:
// CheckJ2kHeader first, then OpenJPEG's errors become a kCorrupt status.
Result<std::vector<int32_t>> DecodeJ2k(const uint8_t* data, size_t size, const ImageShape& expected,
                                       const std::vector<uint8_t>& header = {});

}  // namespace splinemesh

#endif  // SPLINEMESH_BSPLINE_J2K_H_
