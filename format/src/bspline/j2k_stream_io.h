// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Internal to j2k_decoder.cc and j2k_encoder.cc: an in-memory OpenJPEG
// stream and owners for OpenJPEG's objects.
#ifndef SPLINEMESH_BSPLINE_J2K_STREAM_IO_H_
#define SPLINEMESH_BSPLINE_J2K_STREAM_IO_H_

#include <openjpeg.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace splinemesh::j2k_io {

// The big-endian unsigned integer of the n (<= 4) bytes at p.
inline uint32_t Be(const uint8_t* p, int n) {
  uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

struct Buffer {
  std::vector<uint8_t> data;
  size_t pos = 0;
};

inline OPJ_SIZE_T Write(void* src, OPJ_SIZE_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (b->pos + n > b->data.size()) b->data.resize(b->pos + n);
  std::memcpy(b->data.data() + b->pos, src, n);
  b->pos += n;
  return n;
}

inline OPJ_SIZE_T Read(void* dst, OPJ_SIZE_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (b->pos >= b->data.size()) return OPJ_SIZE_T(-1);
  const size_t k = std::min<size_t>(n, b->data.size() - b->pos);
  std::memcpy(dst, b->data.data() + b->pos, k);
  b->pos += k;
  return k;
}

inline OPJ_OFF_T Skip(OPJ_OFF_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (n < 0 && size_t(-n) > b->pos) return -1;
  b->pos = size_t(OPJ_OFF_T(b->pos) + n);
  return n;
}

inline OPJ_BOOL Seek(OPJ_OFF_T n, void* user) {
  Buffer* b = static_cast<Buffer*>(user);
  if (n < 0) return OPJ_FALSE;
  b->pos = size_t(n);
  return OPJ_TRUE;
}

inline void Quiet(const char*, void*) {}

struct CodecDeleter {
  void operator()(opj_codec_t* c) const { opj_destroy_codec(c); }
};
struct StreamDeleter {
  void operator()(opj_stream_t* s) const { opj_stream_destroy(s); }
};
struct ImageDeleter {
  void operator()(opj_image_t* i) const { opj_image_destroy(i); }
};

}  // namespace splinemesh::j2k_io

#endif  // SPLINEMESH_BSPLINE_J2K_STREAM_IO_H_
