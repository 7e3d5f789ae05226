// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "entropy/range_coder.h"

#include <algorithm>
#include <cassert>

namespace splinemesh {

namespace {
constexpr uint32_t kTop = 1u << 24;
}  // namespace

void RangeEncoder::ShiftLow() {
  if (uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = uint8_t(low_ >> 32);
    uint8_t temp = cache_;
    do {
      out_.push_back(uint8_t(temp + carry));
      temp = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = uint8_t(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::EncodeDirectBits(uint32_t value, int nbits) {
  assert(nbits >= 0 && nbits <= 32);
  for (int i = nbits - 1; i >= 0; --i) {
    range_ >>= 1;
    if ((value >> i) & 1) low_ += range_;
    while (range_ < kTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }
}

void RangeEncoder::EncodeUniform(uint32_t value, uint32_t n) {
  assert(n >= 1 && value < n);
  // Split large alphabets into a 16-bit high part and direct low bits so that
  // range / n keeps enough precision.
  int low_bits = 0;
  while ((n - 1) >> low_bits >= (1u << 16)) ++low_bits;
  const uint32_t hi_n = ((n - 1) >> low_bits) + 1;
  const uint32_t hi = value >> low_bits;
  const uint32_t r = range_ / hi_n;
  low_ += uint64_t(r) * hi;
  range_ = hi + 1 == hi_n ? range_ - r * hi : r;
  while (range_ < kTop) {
    range_ <<= 8;
    ShiftLow();
  }
  if (low_bits > 0) EncodeDirectBits(value & ((1u << low_bits) - 1), low_bits);
}

std::vector<uint8_t> RangeEncoder::Finish() {
  for (int i = 0; i < 5; ++i) ShiftLow();
  // The first byte is always zero by construction; drop it (the decoder
  // starts as if it had read it).
  if (!out_.empty()) out_.erase(out_.begin());
  return std::move(out_);
}

RangeDecoder::RangeDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | NextByte();
}

uint32_t RangeDecoder::DecodeDirectBits(int nbits) {
  uint32_t result = 0;
  for (int i = 0; i < nbits; ++i) {
    range_ >>= 1;
    uint32_t bit = code_ >= range_ ? 1 : 0;
    if (bit) code_ -= range_;
    result = (result << 1) | bit;
    Normalize();
  }
  return result;
}

uint32_t RangeDecoder::DecodeUniform(uint32_t n) {
  if (n <= 1) return 0;
  int low_bits = 0;
  while ((n - 1) >> low_bits >= (1u << 16)) ++low_bits;
  const uint32_t hi_n = ((n - 1) >> low_bits) + 1;
  const uint32_t r = range_ / hi_n;
  // The last symbol owns the remainder range - r * hi_n too, so a quotient
  // of hi_n or more is that symbol, not corruption.
  const uint32_t hi = std::min(code_ / r, hi_n - 1);
  code_ -= r * hi;
  range_ = hi + 1 == hi_n ? range_ - r * hi : r;
  Normalize();
  uint32_t value = hi << low_bits;
  if (low_bits > 0) value |= DecodeDirectBits(low_bits);
  if (value >= n) {
    corrupt_ = true;
    value = n - 1;
  }
  return value;
}

void UIntModel::Encode(RangeEncoder* e, uint32_t v) {
  const uint64_t w = uint64_t(v) + 1;
  int len = 0;  // number of bits below the leading one
  while ((w >> (len + 1)) != 0) ++len;
  for (int i = 0; i < len; ++i) e->EncodeBit(&length_[i], 1);
  if (len < 32) e->EncodeBit(&length_[len], 0);
  // Mantissa: len bits below the leading one, most significant first.
  int i = len - 1;
  uint32_t ctx = 1;
  for (int k = 0; k < kAdaptiveBits && i >= 0; ++k, --i) {
    const int bit = int((w >> i) & 1);
    e->EncodeBit(&mantissa_[len][ctx], bit);
    ctx = (ctx << 1) | uint32_t(bit);
  }
  if (i >= 0) e->EncodeDirectBits(uint32_t(w & ((uint64_t(1) << (i + 1)) - 1)), i + 1);
}

uint32_t UIntModel::Decode(RangeDecoder* d) {
  int len = 0;
  while (len < 32 && d->DecodeBit(&length_[len])) ++len;
  uint64_t w = 1;
  int i = len - 1;
  uint32_t ctx = 1;
  for (int k = 0; k < kAdaptiveBits && i >= 0; ++k, --i) {
    const int bit = d->DecodeBit(&mantissa_[len][ctx]);
    w = (w << 1) | uint64_t(bit);
    ctx = (ctx << 1) | uint32_t(bit);
  }
  if (i >= 0) w = (w << (i + 1)) | d->DecodeDirectBits(i + 1);
  return uint32_t(w - 1);  // len == 32 with w = 2^33-1 would wrap; encoder never emits it.
}

Status DecoderStatus(const RangeDecoder& d, const char* what, bool finished) {
  if (!d.failed() && (!finished || d.unused() == 0)) return Status::Ok();
  if (d.overrun()) return Truncated(std::string(what) + ": payload ended early");
  if (d.failed()) return Corrupt(std::string(what) + ": payload is corrupt");
  return Corrupt(std::string(what) + ": " + std::to_string(d.unused()) + " payload bytes left unread");
}

}  // namespace splinemesh
