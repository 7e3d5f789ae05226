// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Little-endian byte writer and a bounds-checked byte reader. Every read from a
// stream goes through ByteReader; a read past the end is a kTruncated status,
// never undefined behaviour (model: draco/core/decoder_buffer.h).
#ifndef SPLINEMESH_CONTAINER_BYTE_IO_H_
#define SPLINEMESH_CONTAINER_BYTE_IO_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "splinemesh/status.h"

namespace splinemesh {

// Longest varints: of any 64-bit value, and of one below 2^35.
constexpr size_t kMaxVarintBytes = 10;
constexpr size_t kMaxVarint32Bytes = 5;

// Bytes of v as a varint.
inline size_t VarintSize(uint64_t v) {
  size_t n = 1;
  for (; v >= 0x80; v >>= 7) ++n;
  return n;
}

class ByteWriter {
 public:
  void PutU8(uint8_t v) { bytes_.push_back(v); }
  void PutU16(uint16_t v) { for (int i = 0; i < 2; ++i) bytes_.push_back(uint8_t(v >> (8 * i))); }
  void PutU32(uint32_t v) { for (int i = 0; i < 4; ++i) bytes_.push_back(uint8_t(v >> (8 * i))); }
  void PutF32(float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    PutU32(v);
  }
  // Unsigned LEB128: 7 bits per byte, low groups first, high bit = more.
  void PutVarint(uint64_t v) {
    while (v >= 0x80) {
      bytes_.push_back(uint8_t(v) | 0x80);
      v >>= 7;
    }
    bytes_.push_back(uint8_t(v));
  }
  void PutBytes(const uint8_t* data, size_t size) { bytes_.insert(bytes_.end(), data, data + size); }
  void PutBytes(const std::vector<uint8_t>& b) { PutBytes(b.data(), b.size()); }

  size_t size() const { return bytes_.size(); }
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

 private:
  std::vector<uint8_t> bytes_;
};

// Reads from a (pointer, size) pair it does not own. Safe on untrusted input.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size, std::string what = "stream")
      : data_(data), size_(size), what_(std::move(what)) {}

  size_t remaining() const { return size_ - pos_; }
  size_t position() const { return pos_; }
  const uint8_t* current() const { return data_ + pos_; }

  Status GetU8(uint8_t* v) {
    SM_RETURN_IF_ERROR(Need(1));
    *v = data_[pos_++];
    return Status::Ok();
  }
  Status GetU16(uint16_t* v) {
    SM_RETURN_IF_ERROR(Need(2));
    *v = uint16_t(data_[pos_] | (data_[pos_ + 1] << 8));
    pos_ += 2;
    return Status::Ok();
  }
  Status GetU32(uint32_t* v) {
    SM_RETURN_IF_ERROR(Need(4));
    uint32_t r = 0;
    for (int i = 0; i < 4; ++i) r |= uint32_t(data_[pos_ + i]) << (8 * i);
    pos_ += 4;
    *v = r;
    return Status::Ok();
  }
  Status GetF32(float* f) {
    uint32_t v;
    SM_RETURN_IF_ERROR(GetU32(&v));
    std::memcpy(f, &v, 4);
    return Status::Ok();
  }
  // Unsigned LEB128 of at most 10 bytes; over-long or overflowing encodings are corrupt.
  Status GetVarint(uint64_t* v) {
    uint64_t r = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      uint8_t b;
      SM_RETURN_IF_ERROR(GetU8(&b));
      if (shift == 63 && (b & 0x7e)) return Corrupt(what_ + ": varint overflows 64 bits");
      r |= uint64_t(b & 0x7f) << shift;
      if (!(b & 0x80)) {
        *v = r;
        return Status::Ok();
      }
    }
    return Corrupt(what_ + ": varint longer than 10 bytes");
  }
  // A varint that must not exceed `max` (a sanity cap); larger is kLimitExceeded.
  Status GetCount(uint64_t max, uint64_t* v, const char* name) {
    SM_RETURN_IF_ERROR(GetVarint(v));
    if (*v > max) {
      return LimitExceeded(what_ + ": " + name + " = " + std::to_string(*v) + " exceeds the limit " +
                           std::to_string(max));
    }
    return Status::Ok();
  }
  Status GetBytes(size_t n, const uint8_t** out) {
    SM_RETURN_IF_ERROR(Need(n));
    *out = data_ + pos_;
    pos_ += n;
    return Status::Ok();
  }

 private:
  Status Need(size_t n) const {
    if (n > remaining()) {
      return Truncated(what_ + ": needs " + std::to_string(n) + " more bytes at offset " +
                       std::to_string(pos_) + ", " + std::to_string(remaining()) + " left");
    }
    return Status::Ok();
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  std::string what_;
};

}  // namespace splinemesh

#endif  // SPLINEMESH_CONTAINER_BYTE_IO_H_
