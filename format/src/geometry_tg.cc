// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "geometry_tg.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "byte_io.h"
#include "range_coder.h"

namespace splinemesh {

namespace {

constexpr int kActivityBuckets = 16;
constexpr int kMaxLength = 18;  // bit length of |residual| for bits <= 16, plus slack

int BitLength(uint32_t v) {
  int n = 0;
  while (v) {
    ++n;
    v >>= 1;
  }
  return n;
}

// Vertex -> corners of the TG faces that have no dummy vertex.
struct CornerIndex {
  std::vector<uint32_t> start;  // per TG vertex + 1
  std::vector<CornerId> corners;
  CornerIndex(const TgConnectivity& tg, const Layout& L) {
    start.assign(size_t(tg.num_vertices) + 1, 0);
    const size_t n = tg.faces.size();
    auto real = [&](CornerId c) {
      const CornerId b = 3 * FaceOf(c);
      return L.welded_of[tg.faces[b]] != kInvalidId && L.welded_of[tg.faces[b + 1]] != kInvalidId &&
             L.welded_of[tg.faces[b + 2]] != kInvalidId;
    };
    for (CornerId c = 0; c < n; ++c) {
      if (real(c)) ++start[tg.faces[c] + 1];
    }
    for (size_t v = 0; v < tg.num_vertices; ++v) start[v + 1] += start[v];
    corners.resize(start.back());
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (CornerId c = 0; c < n; ++c) {
      if (real(c)) corners[fill[tg.faces[c]]++] = c;
    }
  }
};

struct ResidualModels {
  BitTreeModel<5> length[3][3][kActivityBuckets];
  BitModel sign[3];
  BitModel mantissa[3][kMaxLength + 1][4];
};

struct Context {
  int npred_class;  // 0: no parallelogram, 1: one, 2: several
  int activity;     // 0..kActivityBuckets-1
};

// Shared by encoder and decoder: predicts welded vertex w from the already
// decoded vertices (welded ids < w).
class Predictor {
 public:
  Predictor(const TgConnectivity& tg, const Layout& L, int bits)
      : tg_(tg), L_(L), index_(tg, L), max_q_((1 << bits) - 1), res_len_(size_t(L.num_welded) * 3, 0) {}

  Context Predict(uint32_t w, const std::vector<int32_t>& q, int32_t pred[3]) const {
    int64_t sum[3] = {0, 0, 0};
    int npar = 0;
    int64_t nsum[3] = {0, 0, 0};
    int nnb = 0;
    int act_sum = 0;
    const uint32_t d = L_.master[w];
    if (d != kInvalidId) {
      for (uint32_t i = index_.start[d]; i < index_.start[d + 1]; ++i) {
        const CornerId c = index_.corners[i];
        const uint32_t wa = L_.welded_of[tg_.faces[NextCorner(c)]];
        const uint32_t wb = L_.welded_of[tg_.faces[PrevCorner(c)]];
        // Neighbours through this corner's outgoing edge (each edge is seen
        // once from each side, so count the `a` end only).
        if (wa < w) {
          for (int k = 0; k < 3; ++k) nsum[k] += q[3 * wa + k];
          act_sum += res_len_[3 * wa] + res_len_[3 * wa + 1] + res_len_[3 * wa + 2];
          ++nnb;
        }
        if (wa >= w || wb >= w) continue;
        const CornerId o = tg_.opposite[c];
        if (o == kInvalidId) continue;
        const uint32_t wo = L_.welded_of[tg_.faces[o]];
        if (wo >= w) continue;  // unknown, or a dummy (kInvalidId)
        for (int k = 0; k < 3; ++k) sum[k] += int64_t(q[3 * wa + k]) + q[3 * wb + k] - q[3 * wo + k];
        ++npar;
      }
    }
    Context ctx;
    if (npar > 0) {
      for (int k = 0; k < 3; ++k) pred[k] = Clamp(RoundDiv(sum[k], npar));
      ctx.npred_class = npar == 1 ? 1 : 2;
    } else if (nnb > 0) {
      for (int k = 0; k < 3; ++k) pred[k] = Clamp(RoundDiv(nsum[k], nnb));
      ctx.npred_class = 0;
    } else if (w > 0) {
      for (int k = 0; k < 3; ++k) pred[k] = q[3 * (w - 1) + k];
      ctx.npred_class = 0;
    } else {
      for (int k = 0; k < 3; ++k) pred[k] = (max_q_ + 1) / 2;
      ctx.npred_class = 0;
    }
    if (nnb > 0) {
      // Mean residual length per coordinate of the neighbours, in 1/2 units.
      ctx.activity = std::min(kActivityBuckets - 1, (2 * act_sum + 3 * nnb / 2) / (3 * nnb));
    } else {
      ctx.activity = w > 0 ? std::min(kActivityBuckets - 1, 2 * (res_len_[3 * (w - 1)] + res_len_[3 * (w - 1) + 1] +
                                                                  res_len_[3 * (w - 1) + 2]) / 3)
                           : kActivityBuckets - 1;
    }
    return ctx;
  }

  void Record(uint32_t w, const int32_t r[3]) {
    for (int k = 0; k < 3; ++k) res_len_[3 * w + k] = uint8_t(BitLength(uint32_t(std::abs(r[k]))));
  }
  int32_t max_q() const { return max_q_; }

 private:
  static int32_t RoundDiv(int64_t s, int n) {
    return int32_t(s >= 0 ? (s + n / 2) / n : -((-s + n / 2) / n));
  }
  int32_t Clamp(int32_t v) const { return std::clamp<int32_t>(v, 0, max_q_); }

  const TgConnectivity& tg_;
  const Layout& L_;
  CornerIndex index_;
  int32_t max_q_;
  std::vector<uint8_t> res_len_;
};

void EncodeResidual(RangeEncoder* e, ResidualModels* m, int k, const Context& ctx, int32_t r) {
  const uint32_t mag = uint32_t(std::abs(r));
  const int len = BitLength(mag);
  m->length[k][ctx.npred_class][ctx.activity].Encode(e, uint32_t(len));
  if (len == 0) return;
  e->EncodeBit(&m->sign[k], r < 0);
  // Bits below the leading one: the top two adaptive, the rest direct.
  int i = len - 2;
  uint32_t node = 1;
  for (int j = 0; j < 2 && i >= 0; ++j, --i) {
    const int bit = (mag >> i) & 1;
    e->EncodeBit(&m->mantissa[k][len][node], bit);
    node = (node << 1) | uint32_t(bit);
  }
  if (i >= 0) e->EncodeDirectBits(mag & ((1u << (i + 1)) - 1), i + 1);
}

int32_t DecodeResidual(RangeDecoder* d, ResidualModels* m, int k, const Context& ctx) {
  const int len = int(m->length[k][ctx.npred_class][ctx.activity].Decode(d));
  if (len == 0) return 0;
  if (len > kMaxLength) return INT32_MIN;  // corrupt
  const bool neg = d->DecodeBit(&m->sign[k]) != 0;
  uint32_t mag = 1;
  int i = len - 2;
  uint32_t node = 1;
  for (int j = 0; j < 2 && i >= 0; ++j, --i) {
    const int bit = d->DecodeBit(&m->mantissa[k][len][node]);
    mag = (mag << 1) | uint32_t(bit);
    node = (node << 1) | uint32_t(bit);
  }
  if (i >= 0) mag = (mag << (i + 1)) | d->DecodeDirectBits(i + 1);
  return neg ? -int32_t(mag) : int32_t(mag);
}

struct Quantizer {
  float min[3];
  float range;
  int bits;
  float Step() const { return range > 0 ? range / float((1 << bits) - 1) : 0.0f; }
  float Dequantize(int k, int32_t q) const { return min[k] + float(q) * Step(); }
};

}  // namespace

Status EncodeGeometryTg(const std::vector<float>& positions, int bits, const TgConnectivity& tg,
                        const Layout& layout, ByteWriter* out, std::vector<float>* decoded) {
  if (bits < 1 || bits > 16) return InvalidArgument("position bits must be in 1..16");
  const uint32_t n = layout.num_welded;
  Quantizer qz{{0, 0, 0}, 0, bits};
  if (n > 0) {
    float mx[3];
    for (int k = 0; k < 3; ++k) qz.min[k] = mx[k] = positions[k];
    for (uint32_t v = 0; v < n; ++v) {
      for (int k = 0; k < 3; ++k) {
        qz.min[k] = std::min(qz.min[k], positions[3 * v + k]);
        mx[k] = std::max(mx[k], positions[3 * v + k]);
      }
    }
    for (int k = 0; k < 3; ++k) qz.range = std::max(qz.range, mx[k] - qz.min[k]);
    if (!std::isfinite(qz.range)) return InvalidArgument("positions span more than the float range");
  }
  const int32_t max_q = (1 << bits) - 1;
  const double scale = qz.range > 0 ? double(max_q) / double(qz.range) : 0.0;
  std::vector<int32_t> q(size_t(n) * 3);
  for (size_t i = 0; i < q.size(); ++i) {
    const double t = std::floor((double(positions[i]) - qz.min[i % 3]) * scale + 0.5);
    q[i] = int32_t(std::clamp(t, 0.0, double(max_q)));
  }

  out->PutU8(uint8_t(bits));
  for (int k = 0; k < 3; ++k) out->PutF32(qz.min[k]);
  out->PutF32(qz.range);

  RangeEncoder enc;
  auto models = std::make_unique<ResidualModels>();
  Predictor pred(tg, layout, bits);
  for (uint32_t w = 0; w < n; ++w) {
    int32_t p[3];
    const Context ctx = pred.Predict(w, q, p);
    int32_t r[3];
    for (int k = 0; k < 3; ++k) {
      r[k] = q[3 * w + k] - p[k];
      EncodeResidual(&enc, models.get(), k, ctx, r[k]);
    }
    pred.Record(w, r);
  }
  out->PutBytes(enc.Finish());

  decoded->resize(q.size());
  for (size_t i = 0; i < q.size(); ++i) (*decoded)[i] = qz.Dequantize(int(i % 3), q[i]);
  return Status::Ok();
}

Status DecodeGeometryTg(ByteReader* in, const TgConnectivity& tg, const Layout& layout,
                        std::vector<float>* positions) {
  uint8_t bits;
  SM_RETURN_IF_ERROR(in->GetU8(&bits));
  if (bits < 1 || bits > 16) return Corrupt("geometry: position bits " + std::to_string(bits) + " outside 1..16");
  Quantizer qz;
  qz.bits = bits;
  for (int k = 0; k < 3; ++k) SM_RETURN_IF_ERROR(in->GetF32(&qz.min[k]));
  SM_RETURN_IF_ERROR(in->GetF32(&qz.range));
  if (!std::isfinite(qz.range) || qz.range < 0 || !std::isfinite(qz.min[0]) || !std::isfinite(qz.min[1]) ||
      !std::isfinite(qz.min[2])) {
    return Corrupt("geometry: bad quantization box");
  }
  const uint32_t n = layout.num_welded;
  const size_t payload = in->remaining();
  const uint8_t* bytes;
  SM_RETURN_IF_ERROR(in->GetBytes(payload, &bytes));
  RangeDecoder dec(bytes, payload);
  auto models = std::make_unique<ResidualModels>();
  Predictor pred(tg, layout, bits);
  const int32_t max_q = pred.max_q();
  std::vector<int32_t> q(size_t(n) * 3);
  for (uint32_t w = 0; w < n; ++w) {
    int32_t p[3];
    const Context ctx = pred.Predict(w, q, p);
    int32_t r[3];
    for (int k = 0; k < 3; ++k) {
      r[k] = DecodeResidual(&dec, models.get(), k, ctx);
      const int64_t v = int64_t(p[k]) + r[k];
      if (r[k] == INT32_MIN || v < 0 || v > max_q) return Corrupt("geometry: position outside the quantization box");
      q[3 * w + k] = int32_t(v);
    }
    pred.Record(w, r);
    if ((w & 1023) == 0 && dec.failed()) return Truncated("geometry: payload ended early or is corrupt");
  }
  if (dec.overrun()) return Truncated("geometry: payload ended early");
  if (dec.failed()) return Corrupt("geometry: payload is corrupt");
  positions->resize(q.size());
  for (size_t i = 0; i < q.size(); ++i) (*positions)[i] = qz.Dequantize(int(i % 3), q[i]);
  return Status::Ok();
}

}  // namespace splinemesh
