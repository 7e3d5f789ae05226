// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// One coding interface for both directions of a range-coded payload, so that
// a coder is written once and its encoder and decoder run the same code with
// the same models and contexts (they cannot drift). A coder is a function
// template over `kEncode`; every call takes the value to write and returns
// the value coded (the argument when encoding, the decoded one otherwise):
//
//   template <bool kEncode>
//   Status CodeThing(Io<kEncode>& io, Models* m, uint32_t* v) {
//     *v = io.UInt(&m->value, kEncode ? *v : 0);
//     return io.Check("thing", false);
//   }
#ifndef SPLINEMESH_ENTROPY_CODER_IO_H_
#define SPLINEMESH_ENTROPY_CODER_IO_H_

#include <cstdint>

#include "entropy/range_coder.h"
#include "splinemesh/status.h"

namespace splinemesh {

template <bool kEncode>
struct Io {
  RangeEncoder* e = nullptr;  // encoding
  RangeDecoder* d = nullptr;  // decoding

  int Bit(BitModel* m, int bit) {
    if constexpr (kEncode) {
      e->EncodeBit(m, bit);
      return bit;
    } else {
      return d->DecodeBit(m);
    }
  }
  // `n` (<= 32) equiprobable bits.
  uint32_t Direct(uint32_t v, int n) {
    if constexpr (kEncode) {
      e->EncodeDirectBits(v, n);
      return v;
    } else {
      return d->DecodeDirectBits(n);
    }
  }
  template <int kBits>
  uint32_t Tree(BitTreeModel<kBits>* m, uint32_t v) {
    if constexpr (kEncode) {
      m->Encode(e, v);
      return v;
    } else {
      return m->Decode(d);
    }
  }
  uint32_t UInt(UIntModel* m, uint32_t v) {
    if constexpr (kEncode) {
      m->Encode(e, v);
      return v;
    } else {
      return m->Decode(d);
    }
  }
  // A value uniform in [0, n), n >= 1. Decoding never returns one >= n.
  uint32_t Uniform(uint32_t v, uint32_t n) {
    if constexpr (kEncode) {
      e->EncodeUniform(v, n);
      return v;
    } else {
      return d->DecodeUniform(n);
    }
  }
  bool failed() const {
    if constexpr (kEncode) {
      return false;
    } else {
      return d->failed();
    }
  }
  // The decoder's state as a Status (DecoderStatus); always Ok when encoding.
  Status Check(const char* what, bool finished) const {
    if constexpr (kEncode) {
      return Status::Ok();
    } else {
      return DecoderStatus(*d, what, finished);
    }
  }
};

}  // namespace splinemesh

#endif  // SPLINEMESH_ENTROPY_CODER_IO_H_
