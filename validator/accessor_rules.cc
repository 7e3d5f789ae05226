// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Accessors of a compressed primitive against its decoded stream: POSITION is
// VEC3 FLOAT with the decoded count and bounds, indices are unsigned SCALARs
// with 3 per decoded face in a component type wide enough, every other
// vertex accessor has the decoded count; and the data-source rules that
// depend on extensionsRequired (rule 10 of the spec's JSON validity rules).
#include <cfloat>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "rules.h"

namespace splinemesh::validator {

namespace {

constexpr uint64_t kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125, kFloat = 5126;

std::string ComponentTypeText(uint64_t component_type) {
  switch (component_type) {
    case 5120: return "BYTE";
    case kUnsignedByte: return "UNSIGNED_BYTE";
    case 5122: return "SHORT";
    case kUnsignedShort: return "UNSIGNED_SHORT";
    case kUnsignedInt: return "UNSIGNED_INT";
    case kFloat: return "FLOAT";
    default: return std::to_string(component_type);
  }
}

std::string ComponentTypeName(const AccessorFacts& a) {
  return a.has_component_type ? ComponentTypeText(a.component_type) : "?";
}

std::string Format(const AccessorFacts& a) {
  return (a.has_type ? a.type : "?") + "/" + ComponentTypeName(a) + (a.normalized ? " normalized" : "");
}

// Rule 10: with the extension required, the accessor's data comes from the
// stream only; otherwise it needs a bufferView (the fallback), recorded here
// for EXT_BSPLINE_NOT_REQUIRED.
void CheckDataSource(RuleContext* ctx, const AccessorFacts& a, const char* role) {
  if (ctx->ext_required) {
    const std::pair<bool, const char*> properties[] = {
        {a.has_buffer_view, "bufferView"}, {a.has_byte_offset, "byteOffset"}, {a.has_sparse, "sparse"}};
    for (const auto& [present, property] : properties) {
      if (!present) continue;
      ctx->sink->Add(IssueCode::kExtRequiredAccessorHasData, PointerAppend(a.pointer, property),
                     {{"role", role}, {"property", property}});
    }
  } else if (!a.has_buffer_view && ctx->accessor_without_fallback.empty()) {
    ctx->accessor_without_fallback = std::to_string(a.index);
  }
}

// True when a fallback should be compared: the extension is optional, the
// accessor has data and the stream decoded.
bool HasFallbackToCompare(const RuleContext& ctx, const AccessorFacts& a, const DecodedStream* stream) {
  return !ctx.ext_required && a.has_buffer_view && stream != nullptr;
}

// accessor.min or .max as 3 numbers, or report EXT_BSPLINE_POSITION_BOUNDS_MISSING.
bool ReadBound(RuleContext* ctx, const AccessorFacts& a, const char* key, double out[3]) {
  const Json* v = Member(*a.obj, key);
  bool ok = v != nullptr && v->is_array() && v->size() == 3;
  for (size_t k = 0; ok && k < 3; ++k) {
    ok = (*v)[k].is_number();
    if (ok) out[k] = (*v)[k].get<double>();
  }
  if (!ok) {
    ctx->sink->Add(IssueCode::kExtPositionBoundsMissing, v == nullptr ? a.pointer : PointerAppend(a.pointer, key),
                   {{"property", key}});
  }
  return ok;
}

}  // namespace

AccessorFacts ReadAccessor(RuleContext* ctx, const Json& ref, const std::string& ref_pointer) {
  AccessorFacts a;
  a.obj = ResolveReference(ctx->root, "accessors", ref, ref_pointer, ctx->sink, &a.index);
  if (a.obj == nullptr) return a;
  a.ok = true;
  a.pointer = PointerAppend("/accessors", a.index);
  a.has_count = ReadRequiredUint(*a.obj, a.pointer, "count", ctx->sink, &a.count);
  a.has_type = ReadRequiredString(*a.obj, a.pointer, "type", ctx->sink, &a.type);
  a.has_component_type = ReadRequiredUint(*a.obj, a.pointer, "componentType", ctx->sink, &a.component_type);
  a.has_buffer_view = Member(*a.obj, "bufferView") != nullptr;
  a.has_byte_offset = Member(*a.obj, "byteOffset") != nullptr;
  a.has_sparse = Member(*a.obj, "sparse") != nullptr;
  const Json* normalized = Member(*a.obj, "normalized");
  a.normalized = normalized != nullptr && normalized->is_boolean() && normalized->get<bool>();
  return a;
}

void CheckPositionAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                           const DecodedStream* stream) {
  IssueSink* sink = ctx->sink;
  const bool format_ok = a.has_type && a.type == "VEC3" && a.has_component_type && a.component_type == kFloat &&
                         !a.normalized;
  if (a.has_type && a.has_component_type && !format_ok) {
    sink->Add(IssueCode::kExtPositionAccessorInvalidFormat, ref_pointer, {{"format", Format(a)}});
  }
  CheckDataSource(ctx, a, "POSITION");
  double declared_min[3], declared_max[3];
  const bool has_min = ReadBound(ctx, a, "min", declared_min);
  const bool has_max = ReadBound(ctx, a, "max", declared_max);
  if (stream == nullptr) return;
  const bool count_ok = a.has_count && a.count == stream->vertices;
  if (a.has_count && !count_ok) {
    sink->Add(IssueCode::kExtPositionCountMismatch, ref_pointer,
              {{"count", std::to_string(a.count)}, {"expected", std::to_string(stream->vertices)}});
  }
  if (format_ok && count_ok && HasFallbackToCompare(*ctx, a, stream)) CheckFallback(ctx, a, "POSITION", *stream);
  if (stream->vertices == 0) return;
  // Writers should give the exact binary32 values (a warning otherwise); an
  // error needs a difference beyond 1e-6 of the largest side of the box plus
  // the rounding of a float of that magnitude.
  float extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::fmax(extent, stream->max[k] - stream->min[k]);
  auto check = [&](bool has, const double declared[3], const float decoded[3], const char* key, IssueCode code) {
    if (!has) return;
    for (int k = 0; k < 3; ++k) {
      const std::string pointer = PointerAppend(PointerAppend(a.pointer, key), uint64_t(k));
      const std::vector<IssueArg> args = {
          {"property", key}, {"declared", FormatDouble(declared[k])}, {"decoded", FormatFloat(decoded[k])}};
      const double tolerance = 1e-6 * double(extent) + double(FLT_EPSILON) * std::fabs(double(decoded[k]));
      if (!(std::fabs(declared[k] - double(decoded[k])) <= tolerance)) {
        sink->Add(code, pointer, args);
      } else if (float(declared[k]) != decoded[k]) {
        sink->Add(IssueCode::kExtPositionBoundsInexact, pointer, args);
      }
    }
  };
  check(has_min, declared_min, stream->min, "min", IssueCode::kExtPositionMinMismatch);
  check(has_max, declared_max, stream->max, "max", IssueCode::kExtPositionMaxMismatch);
}

void CheckIndicesAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                          const DecodedStream* stream) {
  IssueSink* sink = ctx->sink;
  const bool unsigned_int_type = a.has_component_type && (a.component_type == kUnsignedByte ||
                                                          a.component_type == kUnsignedShort ||
                                                          a.component_type == kUnsignedInt);
  const bool format_ok = a.has_type && a.type == "SCALAR" && unsigned_int_type && !a.normalized;
  if (a.has_type && a.has_component_type && !format_ok) {
    sink->Add(IssueCode::kExtIndicesAccessorInvalidFormat, ref_pointer, {{"format", Format(a)}});
  }
  CheckDataSource(ctx, a, "indices");
  if (stream == nullptr) return;
  const uint64_t expected = 3 * uint64_t(stream->faces);
  const bool count_ok = a.has_count && a.count == expected;
  if (a.has_count && !count_ok) {
    sink->Add(IssueCode::kExtIndicesCountMismatch, ref_pointer,
              {{"count", std::to_string(a.count)}, {"expected", std::to_string(expected)}});
  }
  bool type_ok = format_ok;
  if (format_ok && stream->faces > 0) {
    // The largest value of the type is the primitive restart value, which
    // cannot be a vertex index.
    const uint64_t restart = a.component_type == kUnsignedByte    ? 0xFF
                             : a.component_type == kUnsignedShort ? 0xFFFF
                                                                  : 0xFFFFFFFFull;
    if (stream->max_index >= restart) {
      type_ok = false;
      sink->Add(IssueCode::kExtIndicesComponentTypeTooSmall, ref_pointer,
                {{"type", ComponentTypeName(a)},
                 {"max_index", std::to_string(stream->max_index)},
                 {"restart", std::to_string(restart)}});
    }
  }
  if (type_ok && count_ok && HasFallbackToCompare(*ctx, a, stream)) CheckFallback(ctx, a, "indices", *stream);
}

void CheckVertexCountAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                              const DecodedStream* stream) {
  if (stream == nullptr || !a.has_count || a.count == stream->vertices) return;
  ctx->sink->Add(IssueCode::kExtAttributeCountMismatch, ref_pointer,
                 {{"count", std::to_string(a.count)}, {"expected", std::to_string(stream->vertices)}});
}

void CheckStreamAttributeAccessor(RuleContext* ctx, const AccessorFacts& a, const std::string& ref_pointer,
                                  const std::string& semantic, uint64_t id, const DecodedStream* stream) {
  CheckDataSource(ctx, a, semantic.c_str());
  if (stream == nullptr || id == 0 || id > stream->mesh.attributes.size()) return;
  CheckVertexCountAccessor(ctx, a, ref_pointer, stream);
  const MeshAttribute& d = stream->mesh.attributes[size_t(id - 1)];
  static const char* kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  static const uint64_t kComponentTypes[] = {kFloat, 5120, kUnsignedByte, 5122, kUnsignedShort, kUnsignedInt};
  const std::string stream_format = std::string(kTypes[d.components]) + "/" +
                                    ComponentTypeText(kComponentTypes[int(d.type)]) + (d.normalized ? " normalized" : "");
  if (!a.has_type || !a.has_component_type || a.type != kTypes[d.components] ||
      a.component_type != kComponentTypes[int(d.type)] || a.normalized != d.normalized) {
    ctx->sink->Add(IssueCode::kExtAttributeAccessorMismatch, ref_pointer,
                   {{"semantic", semantic}, {"format", Format(a)}, {"value", std::to_string(id)},
                    {"stream_format", stream_format}});
    return;
  }
  // Declared bounds against the decoded values.
  const int c = d.components;
  const uint32_t n = uint32_t(d.values.size() / size_t(c));
  if (n == 0) return;
  std::vector<double> lo(d.values.begin(), d.values.begin() + c), hi = lo;
  for (uint32_t v = 0; v < n; ++v) {
    for (int j = 0; j < c; ++j) {
      lo[size_t(j)] = std::min(lo[size_t(j)], d.values[size_t(v) * c + j]);
      hi[size_t(j)] = std::max(hi[size_t(j)], d.values[size_t(v) * c + j]);
    }
  }
  for (const char* property : {"min", "max"}) {
    const Json* declared = Member(*a.obj, property);
    if (declared == nullptr || !declared->is_array() || declared->size() != size_t(c)) continue;
    const std::vector<double>& decoded = property[1] == 'i' ? lo : hi;
    for (int j = 0; j < c; ++j) {
      const Json& e = (*declared)[size_t(j)];
      if (!e.is_number()) continue;
      const double value = e.get<double>();
      const double extent = hi[size_t(j)] - lo[size_t(j)];
      const double tolerance = 1e-6 * extent + double(FLT_EPSILON) * std::fabs(decoded[size_t(j)]);
      if (!(std::fabs(value - decoded[size_t(j)]) <= tolerance)) {
        ctx->sink->Add(IssueCode::kExtAttributeBoundsMismatch, PointerAppend(PointerAppend(a.pointer, property), j),
                       {{"property", property}, {"component", std::to_string(j)}, {"semantic", semantic},
                        {"declared", FormatDouble(value)}, {"decoded", FormatDouble(decoded[size_t(j)])}});
      }
    }
  }
}

void FindIndexOutOfRange(const Mesh& mesh, DecodedStream* out) {
  const uint32_t n = mesh.num_vertices();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= n) {
      out->index_out_of_range = true;
      out->bad_index_position = i;
      out->bad_index_value = mesh.indices[i];
      return;
    }
  }
}

}  // namespace splinemesh::validator
