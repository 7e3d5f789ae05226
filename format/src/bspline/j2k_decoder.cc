// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The decoder half of j2k.h; j2k_encoder.cc has the encoder.
#include <openjpeg.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "bspline/j2k.h"
#include "bspline/j2k_stream_io.h"

namespace splinemesh {

using namespace j2k_io;  // NOLINT: this file's OpenJPEG plumbing

Status CheckJ2kHeader(const uint8_t* data, size_t size, const ImageShape& expected) {
  // SOC, then SIZ: Lsiz Rsiz Xsiz Ysiz XOsiz YOsiz XTsiz YTsiz XTOsiz YTOsiz Csiz
  // (2, 2, 4 x 8, 2 bytes), then Ssiz XRsiz YRsiz per component.
  const size_t need = 4 + 38 + 3 * size_t(expected.components);
  if (size < need) return Corrupt("control images: JPEG 2000 main header cut short");
  if (Be(data, 2) != 0xFF4F || Be(data + 2, 2) != 0xFF51) return Corrupt("control images: not a JPEG 2000 codestream");
  const uint8_t* z = data + 4;
  const uint32_t lsiz = Be(z, 2), xsiz = Be(z + 4, 4), ysiz = Be(z + 8, 4), xo = Be(z + 12, 4), yo = Be(z + 16, 4);
  const uint32_t xt = Be(z + 20, 4), yt = Be(z + 24, 4), xto = Be(z + 28, 4), yto = Be(z + 32, 4), csiz = Be(z + 36, 2);
  if (csiz != expected.components || lsiz != 38 + 3 * csiz || xo > xsiz || yo > ysiz ||
      xsiz - xo != expected.width || ysiz - yo != expected.height) {
    return Corrupt("control images: JPEG 2000 image of the wrong shape");
  }
  // One tile covering the image (what the encoder writes; many tiny tiles
  // would make OpenJPEG allocate per tile before any check of ours).
  if (xt == 0 || yt == 0 || xto > xo || yto > yo || (xsiz - xto - 1) / xt != 0 || (ysiz - yto - 1) / yt != 0) {
    return Corrupt("control images: the JPEG 2000 image is not one tile");
  }
  for (uint32_t c = 0; c < csiz; ++c) {
    const uint8_t* q = z + 38 + 3 * c;
    if (q[0] != uint8_t(expected.precision - 1) || q[1] != 1 || q[2] != 1) {
      return Corrupt("control images: JPEG 2000 components of the wrong format");
    }
  }
  return Status::Ok();
}

std::vector<uint8_t> J2kMainHeader(const ImageShape& shape, uint32_t layers, uint32_t levels) {
  std::vector<uint8_t> h;
  auto put = [&h](uint32_t v, int n) {
    for (int i = n - 1; i >= 0; --i) h.push_back(uint8_t(v >> (8 * i)));
  };
  put(0xFF4F, 2);                                 // SOC
  put(0xFF51, 2);                                 // SIZ
  put(38 + 3 * shape.components, 2);              // Lsiz
  put(0, 2);                                      // Rsiz
  put(shape.width, 4);                            // Xsiz
  put(shape.height, 4);                           // Ysiz
  put(0, 4);                                      // XOsiz
  put(0, 4);                                      // YOsiz
  put(shape.width, 4);                            // XTsiz
  put(shape.height, 4);                           // YTsiz
  put(0, 4);                                      // XTOsiz
  put(0, 4);                                      // YTOsiz
  put(shape.components, 2);                       // Csiz
  for (uint32_t c = 0; c < shape.components; ++c) {
    put(uint32_t(shape.precision - 1), 1);        // Ssiz: unsigned
    put(1, 1);                                    // XRsiz
    put(1, 1);                                    // YRsiz
  }
  put(0xFF52, 2);                                 // COD
  put(12, 2);                                     // Lcod
  put(0, 1);                                      // Scod: default precincts, no SOP / EPH
  put(0, 1);                                      // LRCP
  put(layers, 2);
  put(0, 1);                                      // no component transform
  put(levels, 1);
  put(4, 1);                                      // code-blocks 2^(4 + 2) wide
  put(4, 1);                                      // and high
  put(0, 1);                                      // code-block style
  put(0, 1);                                      // the 9/7 irreversible wavelet
  return h;
}

std::vector<uint8_t> J2kQuantization(int precision, uint32_t levels) {
  // The norms of the 9/7 synthesis basis functions, per subband
  // orientation (LL, HL, LH, HH) and level (0 holds the finest details);
  // past the table, its last column. OpenJPEG's table (opj_dwt_norms_real,
  // the details' last column repeated), which its encoder's step sizes come
  // from.
  static const double kNorm[4][10] = {
      {1.000, 1.965, 4.177, 8.403, 16.90, 33.84, 67.69, 135.3, 270.6, 540.9},
      {2.022, 3.989, 8.355, 17.04, 34.27, 68.63, 137.3, 274.6, 549.0, 549.0},
      {2.022, 3.989, 8.355, 17.04, 34.27, 68.63, 137.3, 274.6, 549.0, 549.0},
      {2.080, 3.865, 8.307, 17.18, 34.71, 69.59, 139.3, 278.6, 557.2, 557.2}};
  const uint32_t bands = 3 * levels + 1;
  std::vector<uint8_t> q;
  q.reserve(5 + 2 * size_t(bands));
  auto put = [&q](uint32_t v, int n) {
    for (int i = n - 1; i >= 0; --i) q.push_back(uint8_t(v >> (8 * i)));
  };
  put(0xFF5C, 2);                 // QCD
  put(3 + 2 * bands, 2);          // Lqcd
  put((2 << 5) | 2, 1);           // Sqcd: 2 guard bits, scalar expounded
  for (uint32_t b = 0; b < bands; ++b) {
    // Band 0 is the LL of the coarsest level; then HL, LH, HH per level,
    // coarsest first. Its norm's column: the band's level counted from 0
    // (the finest details); LL's is `levels`.
    const uint32_t orient = b == 0 ? 0 : (b - 1) % 3 + 1;
    const uint32_t level = b == 0 ? levels : levels - 1 - (b - 1) / 3;
    const uint32_t column = std::min(level, 9u);
    // The step size 1 / norm in 13 fractional bits, as exponent (the
    // precision plus 13, less the bits above the leading one) and 11-bit
    // mantissa (ISO/IEC 15444-1, A.6.4).
    const int32_t s = int32_t(std::floor(8192.0 / kNorm[orient][column]));
    int log2 = 0;
    while ((s >> (log2 + 1)) != 0) ++log2;
    const int32_t n = 11 - log2;
    const uint32_t mantissa = uint32_t(n < 0 ? s >> -n : s << n) & 0x7FF;
    const uint32_t exponent = uint32_t(precision - (log2 - 13));
    put((exponent << 11) | mantissa, 2);
  }
  return q;
}

std::vector<uint8_t> J2kBareHeader(const ImageShape& shape, uint32_t layers, uint32_t levels) {
  std::vector<uint8_t> h = J2kMainHeader(shape, layers, levels);
  const std::vector<uint8_t> q = J2kQuantization(shape.precision, levels);
  h.insert(h.end(), q.begin(), q.end());
  // SOT: Lsot 10, tile 0, Psot 0 (until EOC), tile-part 0 of 1; then SOD.
  static const uint8_t kTilePart[14] = {0xFF, 0x90, 0x00, 0x0A, 0x00, 0x00, 0x00,
                                        0x00, 0x00, 0x00, 0x00, 0x01, 0xFF, 0x93};
  h.insert(h.end(), kTilePart, kTilePart + 14);
  return h;
}

Result<std::vector<int32_t>> DecodeJ2k(const uint8_t* data, size_t size, const ImageShape& expected,
                                       const std::vector<uint8_t>& header) {
  Buffer in;
  in.data.reserve(header.size() + size + 2);
  in.data.assign(header.begin(), header.end());
  in.data.insert(in.data.end(), data, data + size);
  SM_RETURN_IF_ERROR(CheckJ2kHeader(in.data.data(), in.data.size(), expected));
  in.data.push_back(0xFF);
  in.data.push_back(0xD9);
  std::unique_ptr<opj_codec_t, CodecDeleter> codec(opj_create_decompress(OPJ_CODEC_J2K));
  opj_set_error_handler(codec.get(), Quiet, nullptr);
  opj_set_warning_handler(codec.get(), Quiet, nullptr);
  opj_set_info_handler(codec.get(), Quiet, nullptr);
  opj_dparameters_t p;
  opj_set_default_decoder_parameters(&p);
  if (!opj_setup_decoder(codec.get(), &p)) return Internal("JPEG 2000: decoder setup failed");
  std::unique_ptr<opj_stream_t, StreamDeleter> stream(opj_stream_create(1 << 16, OPJ_TRUE));
  opj_stream_set_user_data(stream.get(), &in, nullptr);
  opj_stream_set_user_data_length(stream.get(), in.data.size());
  opj_stream_set_read_function(stream.get(), Read);
  opj_stream_set_skip_function(stream.get(), Skip);
  opj_stream_set_seek_function(stream.get(), Seek);
  opj_image_t* raw = nullptr;
  if (!opj_read_header(stream.get(), codec.get(), &raw)) {
    if (raw) opj_image_destroy(raw);
    return Corrupt("control images: bad JPEG 2000 header");
  }
  std::unique_ptr<opj_image_t, ImageDeleter> image(raw);
  if (image->numcomps != expected.components || image->x1 - image->x0 != expected.width ||
      image->y1 - image->y0 != expected.height) {
    return Corrupt("control images: JPEG 2000 image of the wrong shape");
  }
  for (uint32_t c = 0; c < image->numcomps; ++c) {
    if (image->comps[c].prec != OPJ_UINT32(expected.precision) || image->comps[c].sgnd ||
        image->comps[c].dx != 1 || image->comps[c].dy != 1) {
      return Corrupt("control images: JPEG 2000 components of the wrong format");
    }
  }
  if (!opj_decode(codec.get(), stream.get(), image.get()) || !opj_end_decompress(codec.get(), stream.get())) {
    return Corrupt("control images: JPEG 2000 data does not decode");
  }
  const size_t plane = size_t(expected.width) * expected.height;
  std::vector<int32_t> out(plane * expected.components);
  const int32_t max = (1 << expected.precision) - 1;
  for (uint32_t c = 0; c < expected.components; ++c) {
    if (image->comps[c].data == nullptr) return Corrupt("control images: JPEG 2000 component missing");
    for (size_t i = 0; i < plane; ++i) out[c * plane + i] = std::clamp(image->comps[c].data[i], 0, max);
  }
  return out;
}

}  // namespace splinemesh
