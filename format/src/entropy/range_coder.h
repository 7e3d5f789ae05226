// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Binary adaptive range coder (the LZMA construction: 32-bit range, carry
// propagation through a cached byte) and the adaptive models built on it.
// Multi-symbol alphabets are binarized (bit trees, Elias-gamma style integer
// codes) so that every decision has its own adaptive probability.
//
// The decoder is safe on untrusted input: reading past the end of its data
// yields zero bytes and is recorded, and DecodeUniform never returns a value
// out of range (an out-of-range code is recorded as corruption). Callers check
// `failed()` once a section is decoded.
#ifndef SPLINEMESH_ENTROPY_RANGE_CODER_H_
#define SPLINEMESH_ENTROPY_RANGE_CODER_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

// Bits in v (0 for 0): the length the integer codes binarize first.
inline int BitLength(uint32_t v) {
  int n = 0;
  while (v) {
    ++n;
    v >>= 1;
  }
  return n;
}

// Probability that the next bit is 0, in 1/65536 units, with an adaptation rate
// that starts fast (like a frequency count) and settles at 1/2^kMaxShift.
struct BitModel {
  static constexpr int kMaxShift = 5;
  uint16_t p0 = 1u << 15;
  uint8_t seen = 0;

  void Update(int bit) {
    static constexpr uint8_t kShift[8] = {1, 2, 2, 3, 3, 4, 4, 5};
    const int shift = seen < 8 ? kShift[seen] : kMaxShift;
    if (seen < 255) ++seen;
    if (bit) {
      p0 -= p0 >> shift;
      if (p0 < 64) p0 = 64;
    } else {
      p0 += (65536 - p0) >> shift;
      if (p0 > 65536 - 64) p0 = 65536 - 64;
    }
  }
};

class RangeEncoder {
 public:
  void EncodeBit(BitModel* m, int bit) {
    const uint32_t bound = (range_ >> 16) * m->p0;
    if (bit == 0) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    m->Update(bit);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      ShiftLow();
    }
  }
  // `nbits` (<= 32) equiprobable bits, most significant first.
  void EncodeDirectBits(uint32_t value, int nbits);
  // A value uniformly distributed in [0, n), n >= 1.
  void EncodeUniform(uint32_t value, uint32_t n);
  // Flushes and returns the coded bytes. The encoder is spent afterwards.
  std::vector<uint8_t> Finish();

 private:
  void ShiftLow();
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  std::vector<uint8_t> out_;
};

class RangeDecoder {
 public:
  RangeDecoder(const uint8_t* data, size_t size);
  int DecodeBit(BitModel* m) {
    const uint32_t bound = (range_ >> 16) * m->p0;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    m->Update(bit);
    Normalize();
    if (code_ >= range_) corrupt_ = true;  // no encoder leaves the code outside the range
    return bit;
  }
  uint32_t DecodeDirectBits(int nbits);
  uint32_t DecodeUniform(uint32_t n);
  // True once the decoder read past its data or met an impossible code.
  bool failed() const { return overrun_ > 0 || corrupt_; }
  bool overrun() const { return overrun_ > 0; }
  // Bytes not read yet. A decoder reads exactly the bytes its encoder wrote.
  size_t unused() const { return pos_ < size_ ? size_ - pos_ : 0; }

 private:
  uint8_t NextByte() {
    if (pos_ < size_) return data_[pos_++];
    ++overrun_;
    return 0;
  }
  void Normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | NextByte();
    }
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  uint64_t overrun_ = 0;
  bool corrupt_ = false;
};

// A symbol of kBits bits coded as a binary tree of adaptive decisions.
template <int kBits>
struct BitTreeModel {
  BitModel nodes[1 << kBits];
  void Encode(RangeEncoder* e, uint32_t symbol) {
    uint32_t node = 1;
    for (int i = kBits - 1; i >= 0; --i) {
      const int bit = (symbol >> i) & 1;
      e->EncodeBit(&nodes[node], bit);
      node = (node << 1) | bit;
    }
  }
  uint32_t Decode(RangeDecoder* d) {
    uint32_t node = 1;
    for (int i = 0; i < kBits; ++i) node = (node << 1) | d->DecodeBit(&nodes[node]);
    return node - (1u << kBits);
  }
};

// Unsigned integers of any size up to 2^32-1: the bit length of v+1 in unary
// (adaptive), then the bits below the leading one, the top kAdaptiveBits of
// them adaptive per length and the rest equiprobable.
class UIntModel {
 public:
  void Encode(RangeEncoder* e, uint32_t v);
  uint32_t Decode(RangeDecoder* d);

 private:
  static constexpr int kAdaptiveBits = 2;
  BitModel length_[33];
  BitModel mantissa_[33][1 << kAdaptiveBits];
};

// The state of a decoder as a Status: kTruncated if it read past its data,
// kCorrupt on an impossible code; with `finished`, also kCorrupt if bytes
// are left unread.
Status DecoderStatus(const RangeDecoder& d, const char* what, bool finished);

}  // namespace splinemesh

#endif  // SPLINEMESH_ENTROPY_RANGE_CODER_H_
