// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/j2k.h"

#include <openjpeg.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

namespace splinemesh {

namespace {

struct Buffer {
  std::vector<uint8_t> data;
  size_t pos = 0;
};

OPJ_SIZE_T Write(void* src, OPJ_SIZE_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (b->pos + n > b->data.size()) b->data.resize(b->pos + n);
  std::memcpy(b->data.data() + b->pos, src, n);
  b->pos += n;
  return n;
}

OPJ_SIZE_T Read(void* dst, OPJ_SIZE_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (b->pos >= b->data.size()) return OPJ_SIZE_T(-1);
  const size_t k = std::min<size_t>(n, b->data.size() - b->pos);
  std::memcpy(dst, b->data.data() + b->pos, k);
  b->pos += k;
  return k;
}

OPJ_OFF_T Skip(OPJ_OFF_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (n < 0 && size_t(-n) > b->pos) return -1;
  b->pos = size_t(OPJ_OFF_T(b->pos) + n);
  return n;
}

OPJ_BOOL Seek(OPJ_OFF_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (n < 0) return OPJ_FALSE;
  b->pos = size_t(n);
  return OPJ_TRUE;
}

void Quiet(const char*, void*) {}

struct CodecDeleter {
  void operator()(opj_codec_t* c) const { opj_destroy_codec(c); }
};
struct StreamDeleter {
  void operator()(opj_stream_t* s) const { opj_stream_destroy(s); }
};
struct ImageDeleter {
  void operator()(opj_image_t* i) const { opj_image_destroy(i); }
};

// One encode with the first `layers` rate targets, `extra` bytes added to
// the last one's budget. Returns the codestream.
Result<std::vector<uint8_t>> EncodeOnce(const std::vector<int32_t>& samples, const ImageShape& shape,
                                        const std::vector<uint32_t>& layer_bytes, size_t layers, int resolutions,
                                        int extra) {
  std::vector<opj_image_cmptparm_t> params(shape.components);
  for (opj_image_cmptparm_t& p : params) {
    std::memset(&p, 0, sizeof(p));
    p.dx = p.dy = 1;
    p.w = shape.width;
    p.h = shape.height;
    p.prec = OPJ_UINT32(shape.precision);
    p.sgnd = 0;
  }
  std::unique_ptr<opj_image_t, ImageDeleter> image(
      opj_image_create(shape.components, params.data(), OPJ_CLRSPC_UNSPECIFIED));
  if (!image) return Internal("JPEG 2000: cannot create an image");
  image->x0 = image->y0 = 0;
  image->x1 = shape.width;
  image->y1 = shape.height;
  const size_t plane = size_t(shape.width) * shape.height;
  for (uint32_t c = 0; c < shape.components; ++c) {
    std::memcpy(image->comps[c].data, &samples[c * plane], plane * sizeof(int32_t));
  }
  opj_cparameters_t p;
  opj_set_default_encoder_parameters(&p);
  p.tcp_numlayers = int(layers);
  p.cp_disto_alloc = 1;
  const double raw = double(plane) * shape.components * ((shape.precision + 7) / 8);
  for (size_t k = 0; k < layers; ++k) {
    const double budget = double(layer_bytes[k]) + (k + 1 == layers ? extra : 0);
    p.tcp_rates[k] = float(raw / std::max(1.0, budget));
  }
  p.irreversible = 1;
  // Every resolution level needs at least one sample in each direction.
  int levels = resolutions;
  while (levels > 1 && ((shape.width >> (levels - 1)) == 0 || (shape.height >> (levels - 1)) == 0)) --levels;
  p.numresolution = levels;
  p.prog_order = OPJ_LRCP;
  p.tcp_mct = 0;
  p.cblockw_init = p.cblockh_init = 64;
  std::unique_ptr<opj_codec_t, CodecDeleter> codec(opj_create_compress(OPJ_CODEC_J2K));
  opj_set_error_handler(codec.get(), Quiet, nullptr);
  opj_set_warning_handler(codec.get(), Quiet, nullptr);
  opj_set_info_handler(codec.get(), Quiet, nullptr);
  if (!opj_setup_encoder(codec.get(), &p, image.get())) return Internal("JPEG 2000: encoder setup failed");
  Buffer out;
  std::unique_ptr<opj_stream_t, StreamDeleter> stream(opj_stream_create(1 << 16, OPJ_FALSE));
  opj_stream_set_user_data(stream.get(), &out, nullptr);
  opj_stream_set_write_function(stream.get(), Write);
  opj_stream_set_skip_function(stream.get(), Skip);
  opj_stream_set_seek_function(stream.get(), Seek);
  if (!opj_start_compress(codec.get(), image.get(), stream.get()) || !opj_encode(codec.get(), stream.get()) ||
      !opj_end_compress(codec.get(), stream.get())) {
    return Internal("JPEG 2000: encoding failed");
  }
  return std::move(out.data);
}

// Offset of the (only) SOT marker, or 0.
size_t FindSot(const std::vector<uint8_t>& cs) {
  for (size_t i = 2; i + 12 <= cs.size(); ++i) {
    if (cs[i] == 0xFF && cs[i + 1] == 0x90) return i;
  }
  return 0;
}

}  // namespace

Result<J2kStream> EncodeJ2k(const std::vector<int32_t>& samples, const ImageShape& shape,
                            const std::vector<uint32_t>& layer_bytes, int resolutions) {
  if (layer_bytes.empty() || layer_bytes.size() > 64) return InvalidArgument("JPEG 2000: 1 to 64 layers");
  J2kStream out;
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> full,
                      EncodeOnce(samples, shape, layer_bytes, layer_bytes.size(), resolutions, 0));
  if (full.size() < 14 || full[full.size() - 2] != 0xFF || full[full.size() - 1] != 0xD9) {
    return Internal("JPEG 2000: unexpected codestream end");
  }
  // A codestream of the first k layers, cut exactly as in the full one, is
  // its prefix (but for the layer count in COD and the tile-part length),
  // so its length is the layer boundary. OpenJPEG budgets the last layer of
  // a codestream a few bytes differently (the EOC marker), so try small
  // budget corrections until the packets agree; a boundary that cannot be
  // matched merges the layer into the next.
  const size_t full_sot = FindSot(full);
  std::vector<uint32_t> ends;
  for (size_t k = 1; k < layer_bytes.size(); ++k) {
    for (int extra : {0, 1, 2, 3, -1, 4, 5, -2, 6, 8}) {
      SM_ASSIGN_OR_RETURN(std::vector<uint8_t> part, EncodeOnce(samples, shape, layer_bytes, k, resolutions, extra));
      const size_t sot = FindSot(part);
      const size_t len = part.size() - 2;
      if (sot != full_sot || sot == 0 || len > full.size() ||
          !std::equal(part.begin() + std::ptrdiff_t(sot + 12), part.begin() + std::ptrdiff_t(len),
                      full.begin() + std::ptrdiff_t(sot + 12))) {
        continue;
      }
      if (ends.empty() || len > ends.back()) ends.push_back(uint32_t(len));
      break;
    }
  }
  full.resize(full.size() - 2);  // drop EOC
  while (!ends.empty() && ends.back() >= full.size()) ends.pop_back();
  out.layer_end = std::move(ends);
  out.layer_end.push_back(uint32_t(full.size()));
  const size_t sot = FindSot(full);
  if (sot == 0) return Internal("JPEG 2000: no tile-part");
  for (int i = 0; i < 4; ++i) full[sot + 6 + i] = 0;  // Psot = 0: until EOC
  out.bytes = std::move(full);
  return out;
}

namespace {

uint32_t Be(const uint8_t* p, int n) {
  uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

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

Result<std::vector<int32_t>> DecodeJ2k(const uint8_t* data, size_t size, const ImageShape& expected) {
  SM_RETURN_IF_ERROR(CheckJ2kHeader(data, size, expected));
  Buffer in;
  in.data.assign(data, data + size);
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
