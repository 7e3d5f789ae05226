// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The encoder half of j2k.h (not in the decoder-only library).
#include <openjpeg.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

#include "bspline/j2k.h"
#include "bspline/j2k_stream_io.h"

namespace splinemesh {

namespace {

using namespace j2k_io;  // NOLINT: this file's OpenJPEG plumbing

// The COM marker segment of EncodeOnce's one-letter comment: marker,
// length, registration, the letter.
constexpr int kCommentBytes = 7;

// `resolutions` or fewer: every resolution level needs at least one sample
// in each direction.
int UsedResolutions(const ImageShape& shape, int resolutions) {
  int used = resolutions;
  while (used > 1 && ((shape.width >> (used - 1)) == 0 || (shape.height >> (used - 1)) == 0)) --used;
  return used;
}

// One encode with the first `layers` rate targets, `extra` bytes added to
// the last one's budget. Returns the codestream.
Result<std::vector<uint8_t>> EncodeOnce(const std::vector<int32_t>& samples, const ImageShape& shape,
                                        const std::vector<uint32_t>& layer_bytes, size_t layers, int resolutions,
                                        int extra, size_t header_allowance) {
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
  // OpenJPEG always writes a COM marker segment; a one-letter one, which
  // EncodeJ2k strips. The budgets add the COM and the header the stream
  // leaves out (`header_allowance`). (OpenJPEG's allocation leaves out SOT
  // and SOD, so where the stream keeps them a layer ends about 12 bytes
  // above its target; the rate control's fixed bytes have room for it.) A
  // budget of the whole raw image or more is lossless (OpenJPEG: a rate of
  // at most 1), and only a target of that much may become one.
  char comment[] = "s";
  p.cp_comment = comment;
  for (size_t k = 0; k < layers; ++k) {
    const double target = double(layer_bytes[k]) + (k + 1 == layers ? extra : 0);
    double budget = target + kCommentBytes + double(header_allowance);
    if (target < raw) budget = std::min(budget, raw - 1);
    p.tcp_rates[k] = float(raw / std::max(1.0, budget));
  }
  p.irreversible = 1;
  p.numresolution = UsedResolutions(shape, resolutions);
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

// Removes the COM marker segments of the main header (before the SOT at
// `sot`); returns the bytes removed.
size_t StripComments(std::vector<uint8_t>* cs, size_t sot) {
  size_t removed = 0;
  size_t j = 2;  // after SOC
  while (j + 4 <= sot - removed && (*cs)[j] == 0xFF) {
    const size_t length = (size_t((*cs)[j + 2]) << 8) | (*cs)[j + 3];
    if (length < 2 || j + 2 + length > sot - removed) break;
    if ((*cs)[j + 1] == 0x64) {
      cs->erase(cs->begin() + std::ptrdiff_t(j), cs->begin() + std::ptrdiff_t(j + 2 + length));
      removed += 2 + length;
    } else {
      j += 2 + length;
    }
  }
  return removed;
}

}  // namespace

// The budgets count the header `form` leaves out (j2k.h).
Result<J2kStream> EncodeJ2kAs(const std::vector<int32_t>& samples, const ImageShape& shape,
                              const std::vector<uint32_t>& layer_bytes, int resolutions, J2kForm form) {
  if (layer_bytes.empty() || layer_bytes.size() > 64) return InvalidArgument("JPEG 2000: 1 to 64 layers");
  J2kStream out;
  // What the form leaves out (its size does not depend on the layer count).
  const uint32_t levels = uint32_t(UsedResolutions(shape, resolutions) - 1);
  const size_t h = form == J2kForm::kBare      ? J2kBareHeader(shape, 1, levels).size()
                   : form == J2kForm::kCompact ? J2kMainHeader(shape, 1, levels).size()
                                               : 0;
  // OpenJPEG's budgets leave out SOT and SOD already.
  const size_t allowance = form == J2kForm::kBare ? h - 14 : h;
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> full,
                      EncodeOnce(samples, shape, layer_bytes, layer_bytes.size(), resolutions, 0, allowance));
  if (full.size() < 14 || full[full.size() - 2] != 0xFF || full[full.size() - 1] != 0xD9) {
    return Internal("JPEG 2000: unexpected codestream end");
  }
  // Compact or bare: the header must be what J2kMainHeader or
  // J2kBareHeader makes of the image's shape, COD's layer count and levels,
  // once the COM marker is stripped and Psot zeroed as below (checked before
  // the layer search, which does not change it).
  if (form != J2kForm::kWhole) {
    const size_t cod = J2kMainHeader(shape, 1, levels).size() - 14;
    if (full.size() < cod + 14 || Be(&full[cod], 2) != 0xFF52) return Unsupported("JPEG 2000: another main header");
    out.coded_layers = Be(&full[cod + 6], 2);
    out.levels = full[cod + 9];
    out.compact = true;
    out.bare = form == J2kForm::kBare;
    out.header = out.bare ? J2kBareHeader(shape, out.coded_layers, out.levels)
                          : J2kMainHeader(shape, out.coded_layers, out.levels);
    std::vector<uint8_t> as_stored = full;
    const size_t sot = FindSot(as_stored);
    StripComments(&as_stored, sot);
    const size_t stored_sot = FindSot(as_stored);
    if (stored_sot == 0) return Unsupported("JPEG 2000: no tile-part");
    for (int i = 0; i < 4; ++i) as_stored[stored_sot + 6 + i] = 0;
    if (out.header.size() != h || as_stored.size() < h ||
        !std::equal(out.header.begin(), out.header.end(), as_stored.begin())) {
      return Unsupported("JPEG 2000: another main header");
    }
  }
  // A codestream of the first k layers, cut exactly as in the full one, is
  // its prefix (but for the layer count in COD and the tile-part length),
  // so its length is the layer boundary. OpenJPEG budgets the last layer of
  // a codestream a few bytes differently (the EOC marker), so try small
  // budget corrections until the packets agree; a boundary that cannot be
  // matched merges the layer into the next.
  const size_t full_sot = FindSot(full);
  std::vector<uint32_t> ends;
  std::vector<size_t> ended;  // the target of each end
  for (size_t k = 1; k < layer_bytes.size(); ++k) {
    for (int extra : {0, 1, 2, 3, -1, 4, 5, -2, 6, 8}) {
      SM_ASSIGN_OR_RETURN(std::vector<uint8_t> part,
                          EncodeOnce(samples, shape, layer_bytes, k, resolutions, extra, allowance));
      const size_t sot = FindSot(part);
      const size_t len = part.size() - 2;
      if (sot != full_sot || sot == 0 || len > full.size() ||
          !std::equal(part.begin() + std::ptrdiff_t(sot + 12), part.begin() + std::ptrdiff_t(len),
                      full.begin() + std::ptrdiff_t(sot + 12))) {
        continue;
      }
      if (ends.empty() || len > ends.back()) {
        ends.push_back(uint32_t(len));
        ended.push_back(k - 1);
      }
      break;
    }
  }
  full.resize(full.size() - 2);  // drop EOC
  while (!ends.empty() && ends.back() >= full.size()) {
    ends.pop_back();
    ended.pop_back();
  }
  // The COM marker segment carries nothing a decoder reads (OpenJPEG's
  // default one, "Created by OpenJPEG version ...", took 39 bytes): it
  // goes, and every layer end moves up by its size.
  const size_t com_bytes = StripComments(&full, FindSot(full));
  for (uint32_t& e : ends) e -= uint32_t(com_bytes);
  out.layer_end = std::move(ends);
  out.layer_end.push_back(uint32_t(full.size()));
  out.layer_target = std::move(ended);
  out.layer_target.push_back(layer_bytes.size() - 1);
  const size_t sot = FindSot(full);
  if (sot == 0) return Internal("JPEG 2000: no tile-part");
  for (int i = 0; i < 4; ++i) full[sot + 6 + i] = 0;  // Psot = 0: until EOC
  if (form != J2kForm::kWhole) {
    // The stream leaves the header out (checked above).
    full.erase(full.begin(), full.begin() + std::ptrdiff_t(h));
    for (uint32_t& e : out.layer_end) e -= uint32_t(h);
  }
  out.bytes = std::move(full);
  return out;
}

Result<J2kStream> EncodeJ2k(const std::vector<int32_t>& samples, const ImageShape& shape,
                            const std::vector<uint32_t>& layer_bytes, int resolutions) {
  // Not the header J2kBareHeader or J2kMainHeader describes (another
  // OpenJPEG): the next form, budgeted for what it leaves out.
  for (J2kForm form : {J2kForm::kBare, J2kForm::kCompact}) {
    Result<J2kStream> c = EncodeJ2kAs(samples, shape, layer_bytes, resolutions, form);
    if (c.ok() || c.status().code() != StatusCode::kUnsupported) return c;
  }
  return EncodeJ2kAs(samples, shape, layer_bytes, resolutions, J2kForm::kWhole);
}

}  // namespace splinemesh
