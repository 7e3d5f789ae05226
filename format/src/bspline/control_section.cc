// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "bspline/control_section.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <memory>

#include "bspline/control_image.h"
#include "bspline/reconstruct.h"
#include "entropy/coder_io.h"
#include "entropy/range_coder.h"

namespace splinemesh {

namespace {

constexpr uint64_t kMaxLayerEnd = uint64_t(1) << 31;

struct CornerModels {
  UIntModel delta[3];
};

int32_t CornerPrediction(const std::vector<std::vector<int32_t>>& q, uint32_t p, int k, int c) {
  if (k > 0) return q[p][size_t(3 * (k - 1) + c)];
  if (p > 0) return q[p - 1][size_t(c)];
  return 0;
}

uint32_t ZigZag(int32_t v) { return v >= 0 ? uint32_t(v) << 1 : (uint32_t(-(v + 1)) << 1) | 1; }
int32_t UnZigZag(uint32_t u) { return (u & 1) ? -int32_t(u >> 1) - 1 : int32_t(u >> 1); }

template <bool kEncode>
Status CodeCorners(Io<kEncode>& io, uint32_t num_patches, int bits, std::vector<std::vector<int32_t>>* q) {
  auto m = std::make_unique<CornerModels>();
  const int64_t top = (int64_t(1) << bits) - 1;
  for (uint32_t p = 0; p < num_patches && !io.failed(); ++p) {
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) {
        int32_t& v = (*q)[p][size_t(3 * k + c)];
        const int32_t pred = CornerPrediction(*q, p, k, c);
        const int64_t coded = int64_t(pred) + UnZigZag(io.UInt(&m->delta[c], kEncode ? ZigZag(v - pred) : 0));
        if (coded < 0 || coded > top) return Corrupt("control: corner control point outside its box");
        v = int32_t(coded);
      }
    }
  }
  return io.Check("control corners", true);
}

}  // namespace

Box ControlHeader::ResidualBox() const {
  Box r;
  r.range = residual_range;
  for (int k = 0; k < 3; ++k) r.min[k] = -residual_range / 2;
  return r;
}

size_t ControlHeader::MaxBytes(size_t corner_bytes, size_t layers) {
  // The layer count (at most kMaxLayers) takes one byte; a layer end, at
  // most 2^31, five.
  return kFixedBytes + kMaxVarintBytes + corner_bytes + 1 + kMaxVarint32Bytes * layers;
}

void ControlHeader::Write(ByteWriter* w) const {
  w->PutU8(bare ? 3 : compact ? 1 : 0);  // flags
  w->PutU8(kGutter);
  if (compact || bare) {
    w->PutU8(coded_layers);
    w->PutU8(levels);
  }
  for (int k = 0; k < 3; ++k) w->PutF32(box.min[k]);
  w->PutF32(box.range);
  w->PutF32(residual_range);
  w->PutU8(uint8_t(box.bits));
  w->PutVarint(corners.size());
  w->PutBytes(corners);
  w->PutVarint(layer_end.size());
  for (uint32_t e : layer_end) w->PutVarint(e);
}

Status ControlHeader::Read(ByteReader* r, int minor) {
  uint8_t flags, gutter;
  SM_RETURN_IF_ERROR(r->GetU8(&flags));
  SM_RETURN_IF_ERROR(r->GetU8(&gutter));
  // 1: compact (1.8 on), 3: bare (1.9 on).
  const bool known = flags == 0 || (flags == 1 && minor >= kCompactCodestreamMinor) ||
                     (flags == 3 && minor >= kBareCodestreamMinor);
  if (!known || gutter != kGutter) return Corrupt("control: unknown layout");
  compact = flags != 0;
  bare = flags == 3;
  coded_layers = levels = 0;
  if (compact) {
    SM_RETURN_IF_ERROR(r->GetU8(&coded_layers));
    SM_RETURN_IF_ERROR(r->GetU8(&levels));
    if (coded_layers == 0 || levels > kMaxLevels) return Corrupt("control: bad compact codestream parameters");
  }
  for (int k = 0; k < 3; ++k) SM_RETURN_IF_ERROR(r->GetF32(&box.min[k]));
  SM_RETURN_IF_ERROR(r->GetF32(&box.range));
  if (!box.Valid()) return Corrupt("control: bad quantization box");
  SM_RETURN_IF_ERROR(r->GetF32(&residual_range));
  if (!std::isfinite(residual_range) || residual_range < 0) return Corrupt("control: bad residual range");
  uint8_t corner_bits;
  SM_RETURN_IF_ERROR(r->GetU8(&corner_bits));
  if (corner_bits < 1 || corner_bits > kSampleBits) return Corrupt("control: bad corner precision");
  box.bits = corner_bits;
  uint64_t corner_size;
  SM_RETURN_IF_ERROR(r->GetCount(r->remaining(), &corner_size, "corner bytes"));
  const uint8_t* corner_bytes = nullptr;
  SM_RETURN_IF_ERROR(r->GetBytes(size_t(corner_size), &corner_bytes));
  corners.assign(corner_bytes, corner_bytes + corner_size);
  uint64_t num_layers;
  SM_RETURN_IF_ERROR(r->GetCount(kMaxLayers, &num_layers, "layer count"));
  layer_end.resize(num_layers);
  uint64_t prev = 0;
  for (auto& e : layer_end) {
    uint64_t v;
    SM_RETURN_IF_ERROR(r->GetVarint(&v));
    if (v < prev || v > kMaxLayerEnd) return Corrupt("control: bad layer table");
    e = uint32_t(v);
    prev = v;
  }
  return Status::Ok();
}

std::vector<uint8_t> EncodeCorners(const std::vector<std::vector<int32_t>>& q, int bits) {
  RangeEncoder e;
  Io<true> io;
  io.e = &e;
  std::vector<std::vector<int32_t>> coded = q;
  // Encoding cannot fail: the values come from Box::Quantize.
  (void)CodeCorners(io, uint32_t(q.size()), bits, &coded);
  return e.Finish();
}

Status DecodeCorners(const std::vector<uint8_t>& payload, uint32_t num_patches, int bits,
                     std::vector<std::vector<int32_t>>* q) {
  RangeDecoder d(payload.data(), payload.size());
  Io<false> io;
  io.d = &d;
  q->assign(num_patches, std::vector<int32_t>(12, 0));
  return CodeCorners(io, num_patches, bits, q);
}

std::vector<std::vector<double>> DequantizeCorners(const std::vector<std::vector<int32_t>>& q, const Box& box) {
  std::vector<std::vector<double>> out(q.size(), std::vector<double>(12));
  for (size_t p = 0; p < q.size(); ++p) {
    for (int i = 0; i < 12; ++i) out[p][size_t(i)] = box.Dequantize(i % 3, q[p][size_t(i)]);
  }
  return out;
}

ControlQuantization QuantizeControl(const std::vector<std::vector<double>>& control, uint32_t n, int corner_bits) {
  ControlQuantization cq;
  std::vector<double> all;
  for (const auto& c : control) all.insert(all.end(), c.begin(), c.end());
  cq.box = BoxOf(all);
  cq.box.bits = corner_bits;
  const uint32_t corner_index[4] = {0, n - 1, (n - 1) * n, n * n - 1};
  const size_t num_patches = control.size();
  cq.corner_q.assign(num_patches, std::vector<int32_t>(12));
  for (size_t p = 0; p < num_patches; ++p) {
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) cq.corner_q[p][size_t(3 * k + c)] = cq.box.Quantize(c, control[p][3 * corner_index[k] + c]);
    }
  }
  cq.corner_d = DequantizeCorners(cq.corner_q, cq.box);
  std::vector<std::vector<double>> residual(num_patches);
  double mag = 0;
  for (size_t p = 0; p < num_patches; ++p) {
    residual[p].resize(control[p].size());
    for (uint32_t j = 0; j < n; ++j) {
      for (uint32_t i = 0; i < n; ++i) {
        double base[3];
        BilinearBase(cq.corner_d[p].data(), n, i, j, base);
        for (int c = 0; c < 3; ++c) {
          const size_t at = 3 * (size_t(j) * n + i) + c;
          residual[p][at] = control[p][at] - base[c];
          mag = std::max(mag, std::abs(residual[p][at]));
        }
      }
    }
  }
  // The residual box is centred on zero. Zero itself falls between two
  // samples (32767 and 32768: the range has 65535 steps), so a zero
  // residual decodes as half a step; the samples' precision makes that
  // harmless (spec, "Control section").
  cq.rbox.range = float(2 * mag);
  if (double(cq.rbox.range) < 2 * mag) cq.rbox.range = std::nextafter(cq.rbox.range, FLT_MAX);
  for (int k = 0; k < 3; ++k) cq.rbox.min[k] = -cq.rbox.range / 2;
  cq.grids.resize(num_patches);
  for (size_t p = 0; p < num_patches; ++p) {
    cq.grids[p].resize(residual[p].size());
    for (size_t i = 0; i < residual[p].size(); ++i) cq.grids[p][i] = cq.rbox.Quantize(int(i % 3), residual[p][i]);
  }
  return cq;
}

}  // namespace splinemesh
