// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Uncompressed fallback (spec: "Uncompressed fallback", rule 10): when the
// extension is optional, the POSITION and indices accessors have ordinary
// data, which must equal the decoded stream -- positions bit for bit, indices
// value for value -- because loaders without the extension read it instead.
#include <cstring>
#include <limits>

#include "rules.h"

namespace splinemesh::validator {

namespace {

uint32_t ReadLe(const uint8_t* p, uint64_t size) {
  uint32_t v = 0;
  for (uint64_t i = 0; i < size; ++i) v |= uint32_t(p[i]) << (8 * i);
  return v;
}

// a * b, or the largest uint64_t if that overflows (for messages only).
uint64_t SaturatingMul(uint64_t a, uint64_t b) {
  if (a != 0 && b > std::numeric_limits<uint64_t>::max() / a) return std::numeric_limits<uint64_t>::max();
  return a * b;
}

std::string Vec3(const float v[3]) {
  return "(" + FormatFloat(v[0]) + ", " + FormatFloat(v[1]) + ", " + FormatFloat(v[2]) + ")";
}

}  // namespace

void CheckFallback(RuleContext* ctx, const AccessorFacts& a, const char* role, const DecodedStream& stream) {
  IssueSink* sink = ctx->sink;
  const Json* ref = Member(*a.obj, "bufferView");
  if (ref == nullptr) return;
  uint64_t view_index = 0;
  const Json* view =
      ResolveReference(ctx->root, "bufferViews", *ref, PointerAppend(a.pointer, "bufferView"), sink, &view_index);
  if (view == nullptr) return;
  ViewBytes bytes;
  if (!ctx->resources->BufferViewBytes(view_index, &bytes)) return;

  const bool positions = std::strcmp(role, "POSITION") == 0;
  const uint64_t element = positions ? 12 : a.component_type == 5121 ? 1 : a.component_type == 5123 ? 2 : 4;
  bool has_stride = false, has_offset = false;
  uint64_t stride = 0, offset = 0;
  if (!ReadOptionalUint(*view, PointerAppend("/bufferViews", view_index), "byteStride", sink, &has_stride, &stride) ||
      !ReadOptionalUint(*a.obj, a.pointer, "byteOffset", sink, &has_offset, &offset)) {
    return;
  }
  if (!has_stride) stride = element;
  if (stride < element) return;  // overlapping elements: the Khronos validator reports it
  const uint64_t count = a.count;
  if (count == 0) return;
  const uint64_t size = bytes.size;
  const bool fits = offset <= size && size - offset >= element && (count - 1) <= (size - offset - element) / stride;
  if (!fits) {
    sink->Add(IssueCode::kAccessorTooLong, a.pointer,
              {{"offset", std::to_string(offset)},
               {"length", std::to_string(SaturatingMul(stride, count - 1) + element)},
               {"bufferView", std::to_string(view_index)},
               {"view_length", std::to_string(size)}});
    return;
  }

  const std::vector<float>& decoded_positions = stream.mesh.positions;
  const std::vector<uint32_t>& decoded_indices = stream.mesh.indices;
  for (uint64_t i = 0; i < count; ++i) {
    const uint8_t* p = bytes.data + offset + i * stride;
    std::string fallback, decoded;
    if (positions) {
      const float* want = &decoded_positions[3 * i];
      float got[3];
      bool same = true;
      for (int k = 0; k < 3; ++k) {
        const uint32_t bits = ReadLe(p + 4 * k, 4);
        std::memcpy(&got[k], &bits, 4);
        uint32_t want_bits;
        std::memcpy(&want_bits, &want[k], 4);
        same &= bits == want_bits;
      }
      if (same) continue;
      fallback = Vec3(got);
      decoded = Vec3(want);
    } else {
      const uint32_t got = ReadLe(p, element);
      if (got == decoded_indices[i]) continue;
      fallback = std::to_string(got);
      decoded = std::to_string(decoded_indices[i]);
    }
    sink->Add(IssueCode::kExtFallbackMismatch, a.pointer,
              {{"role", role}, {"element", std::to_string(i)}, {"fallback", fallback}, {"decoded", decoded}});
    return;
  }
}

}  // namespace splinemesh::validator
