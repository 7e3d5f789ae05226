// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The C interface of the WebAssembly decoder (web/dist/splinemesh_decoder.js),
// over the decoder-only library. web/splinemesh.js wraps it as
// createDecoder() -> decode(bytes, {layers, prefixBytes}); nothing here is
// meant to be called from elsewhere.
//
// sm_decode returns a result the caller must give back to sm_free, whatever
// its status; every accessor is safe on any result. Arrays stay valid until
// sm_free. Attribute values are packed in their component type.
#include <emscripten/emscripten.h>

#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "splinemesh/splinemesh.h"

namespace {

struct Attribute {
  splinemesh::AttributeKind kind;
  splinemesh::ComponentType type;
  bool normalized;
  int components;
  int bits;
  std::vector<uint8_t> data;  // packed values
};

int ComponentBytes(splinemesh::ComponentType t) {
  switch (t) {
    case splinemesh::ComponentType::kInt8:
    case splinemesh::ComponentType::kUint8: return 1;
    case splinemesh::ComponentType::kInt16:
    case splinemesh::ComponentType::kUint16: return 2;
    default: return 4;
  }
}

void Pack(double v, splinemesh::ComponentType t, uint8_t* out) {
  switch (t) {
    case splinemesh::ComponentType::kFloat: { const float x = float(v); std::memcpy(out, &x, 4); break; }
    case splinemesh::ComponentType::kInt8: { const int8_t x = int8_t(v); std::memcpy(out, &x, 1); break; }
    case splinemesh::ComponentType::kUint8: { const uint8_t x = uint8_t(v); std::memcpy(out, &x, 1); break; }
    case splinemesh::ComponentType::kInt16: { const int16_t x = int16_t(v); std::memcpy(out, &x, 2); break; }
    case splinemesh::ComponentType::kUint16: { const uint16_t x = uint16_t(v); std::memcpy(out, &x, 2); break; }
    case splinemesh::ComponentType::kUint32: { const uint32_t x = uint32_t(v); std::memcpy(out, &x, 4); break; }
  }
}

}  // namespace

struct SmResult {
  splinemesh::StatusCode code = splinemesh::StatusCode::kOk;
  std::string message;
  int mode = -1;
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::vector<Attribute> attributes;
  std::vector<double> layer_ends;  // stream bytes up to each layer (double: JS numbers)
  int refine_layers = 0;
  splinemesh::DecodeTimings timings;
};

namespace {

// The stages of DecodeTimings, in the order sm_timing numbers them.
constexpr double splinemesh::DecodeTimings::*kStages[] = {
    &splinemesh::DecodeTimings::sections,     &splinemesh::DecodeTimings::connectivity,
    &splinemesh::DecodeTimings::geometry_tg,  &splinemesh::DecodeTimings::patches,
    &splinemesh::DecodeTimings::parameterize, &splinemesh::DecodeTimings::image,
    &splinemesh::DecodeTimings::surfaces,     &splinemesh::DecodeTimings::refine,
    &splinemesh::DecodeTimings::attributes,   &splinemesh::DecodeTimings::total};
constexpr const char* kStageNames[] = {"sections", "connectivity", "geometryTg", "patches", "parameterize",
                                       "image",    "surfaces",     "refine",     "attributes", "total"};
constexpr int kNumStages = int(sizeof(kStageNames) / sizeof(kStageNames[0]));

}  // namespace

extern "C" {

// Decodes `size` bytes. `layers`: 0 all, else the first K (mode bspline);
// `allow_prefix`: the bytes are a prefix of a stream (a progressive load);
// `use_cache`: keep and reuse what a stream's layers share (DecodeCache,
// the module's three most recent bspline streams).
EMSCRIPTEN_KEEPALIVE SmResult* sm_decode(const uint8_t* data, uint32_t size, int layers, int allow_prefix,
                                         int use_cache) {
  static splinemesh::DecodeCache cache(3);
  SmResult* r = new (std::nothrow) SmResult;
  if (r == nullptr) return nullptr;
  static const uint8_t kNone[1] = {0};
  if (data == nullptr) data = kNone;
  splinemesh::DecodeOptions options;
  options.layers = layers;
  options.allow_prefix = allow_prefix != 0;
  options.timings = &r->timings;
  if (use_cache) options.cache = &cache;
  splinemesh::Result<splinemesh::Mesh> mesh = splinemesh::Decode(data, size, options);
  if (!mesh.ok()) {
    r->code = mesh.status().code();
    r->message = mesh.status().message();
    return r;
  }
  auto stats = splinemesh::Inspect(data, size);
  if (stats.ok()) {
    r->mode = int(stats->mode);
    for (size_t end : stats->bspline.layer_prefix) r->layer_ends.push_back(double(end));
    r->refine_layers = int(stats->bspline.refine_layers);
  } else if (allow_prefix) {
    // Inspect reads whole streams; a stream that decodes only as a prefix
    // is in mode bspline (its layer table is the extension's `layers`).
    r->mode = int(splinemesh::GeometryMode::kBspline);
  }
  r->positions = std::move(mesh->positions);
  r->indices = std::move(mesh->indices);
  for (const splinemesh::MeshAttribute& a : mesh->attributes) {
    Attribute out{a.kind, a.type, a.normalized, a.components, a.bits, {}};
    const int bytes = ComponentBytes(a.type);
    out.data.resize(a.values.size() * size_t(bytes));
    for (size_t i = 0; i < a.values.size(); ++i) Pack(a.values[i], a.type, &out.data[i * size_t(bytes)]);
    r->attributes.push_back(std::move(out));
  }
  return r;
}

EMSCRIPTEN_KEEPALIVE void sm_free(SmResult* r) { delete r; }

EMSCRIPTEN_KEEPALIVE int sm_status(const SmResult* r) { return r == nullptr ? int(splinemesh::StatusCode::kInternal) : int(r->code); }
EMSCRIPTEN_KEEPALIVE const char* sm_status_name(int code) {
  return splinemesh::StatusCodeName(splinemesh::StatusCode(code));
}
EMSCRIPTEN_KEEPALIVE const char* sm_message(const SmResult* r) { return r == nullptr ? "out of memory" : r->message.c_str(); }
EMSCRIPTEN_KEEPALIVE int sm_mode(const SmResult* r) { return r == nullptr ? -1 : r->mode; }
EMSCRIPTEN_KEEPALIVE uint32_t sm_num_positions(const SmResult* r) { return r == nullptr ? 0 : uint32_t(r->positions.size()); }
EMSCRIPTEN_KEEPALIVE const float* sm_positions(const SmResult* r) { return r == nullptr ? nullptr : r->positions.data(); }
EMSCRIPTEN_KEEPALIVE uint32_t sm_num_indices(const SmResult* r) { return r == nullptr ? 0 : uint32_t(r->indices.size()); }
EMSCRIPTEN_KEEPALIVE const uint32_t* sm_indices(const SmResult* r) { return r == nullptr ? nullptr : r->indices.data(); }
EMSCRIPTEN_KEEPALIVE int sm_num_attributes(const SmResult* r) { return r == nullptr ? 0 : int(r->attributes.size()); }

static const Attribute* At(const SmResult* r, int i) {
  return r == nullptr || i < 0 || size_t(i) >= r->attributes.size() ? nullptr : &r->attributes[size_t(i)];
}
EMSCRIPTEN_KEEPALIVE int sm_attribute_kind(const SmResult* r, int i) { return At(r, i) ? int(At(r, i)->kind) : -1; }
EMSCRIPTEN_KEEPALIVE const char* sm_attribute_kind_name(int kind) {
  return splinemesh::AttributeKindName(splinemesh::AttributeKind(kind));
}
EMSCRIPTEN_KEEPALIVE int sm_attribute_type(const SmResult* r, int i) { return At(r, i) ? int(At(r, i)->type) : -1; }
EMSCRIPTEN_KEEPALIVE int sm_attribute_components(const SmResult* r, int i) { return At(r, i) ? At(r, i)->components : 0; }
EMSCRIPTEN_KEEPALIVE int sm_attribute_normalized(const SmResult* r, int i) { return At(r, i) ? At(r, i)->normalized : 0; }
EMSCRIPTEN_KEEPALIVE int sm_attribute_bits(const SmResult* r, int i) { return At(r, i) ? At(r, i)->bits : 0; }
EMSCRIPTEN_KEEPALIVE uint32_t sm_attribute_bytes(const SmResult* r, int i) {
  return At(r, i) ? uint32_t(At(r, i)->data.size()) : 0;
}
EMSCRIPTEN_KEEPALIVE const uint8_t* sm_attribute_data(const SmResult* r, int i) {
  return At(r, i) ? At(r, i)->data.data() : nullptr;
}
EMSCRIPTEN_KEEPALIVE int sm_num_layers(const SmResult* r) { return r == nullptr ? 0 : int(r->layer_ends.size()); }
EMSCRIPTEN_KEEPALIVE double sm_layer_end(const SmResult* r, int i) {
  return r == nullptr || i < 0 || size_t(i) >= r->layer_ends.size() ? 0 : r->layer_ends[size_t(i)];
}
EMSCRIPTEN_KEEPALIVE int sm_refine_layers(const SmResult* r) { return r == nullptr ? 0 : r->refine_layers; }
// The decode's time in stage i (0 <= i < sm_num_stages()), milliseconds.
EMSCRIPTEN_KEEPALIVE int sm_num_stages() { return kNumStages; }
EMSCRIPTEN_KEEPALIVE const char* sm_stage_name(int i) { return i >= 0 && i < kNumStages ? kStageNames[i] : ""; }
EMSCRIPTEN_KEEPALIVE double sm_timing(const SmResult* r, int i) {
  return r != nullptr && i >= 0 && i < kNumStages ? r->timings.*kStages[i] : 0.0;
}

}  // extern "C"
