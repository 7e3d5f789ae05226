// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Rules for one primitive with EXT_bspline_mesh_compression: the extension
// object (schema: spec/schema/mesh.primitive.EXT_bspline_mesh_compression
// .schema.json), the primitive's mode / indices / attributes, and the stream
// in the extension's buffer view, read with Inspect() and Decode().
#include <algorithm>
#include <utility>

#include "rules.h"

namespace splinemesh::validator {

namespace {

constexpr uint64_t kTriangles = 4;

// Checks extension.attributes: an object with POSITION = 0 and, for each
// other semantic, the id (1..) of an attribute of the stream's attributes
// section; `stream` is null when the stream could not be inspected. Returns
// the other semantics with their ids.
std::map<std::string, uint64_t> CheckExtensionAttributes(RuleContext* ctx, const Json& prim, const Json& ext,
                                                         const std::string& ext_pointer, const DecodedStream* stream) {
  std::map<std::string, uint64_t> ids;
  const Json* attributes = Member(ext, "attributes");
  if (attributes == nullptr) {
    ctx->sink->Add(IssueCode::kExtMissingAttributes, ext_pointer);
    return ids;
  }
  const std::string pointer = PointerAppend(ext_pointer, "attributes");
  if (!attributes->is_object()) {
    ctx->sink->Add(IssueCode::kExtInvalidAttributes, pointer, {{"value", ValueForMessage(*attributes)}});
    return ids;
  }
  const size_t carried = stream != nullptr ? stream->stats.attributes.size() : 0;
  std::map<uint64_t, std::string> named;
  // One semantic's id (other than POSITION's): a stream attribute, once.
  auto name = [&](const std::string& semantic, const Json& value, const std::string& at, const std::string& key) {
    uint64_t id = 0;
    if (!AsUint(value, &id)) {
      ctx->sink->Add(IssueCode::kExtInvalidAttributeId, at,
                     {{"semantic", semantic}, {"value", ValueForMessage(value)}, {"expected", "a non-negative integer"}});
    } else if (stream != nullptr && (id == 0 || id > carried)) {
      ctx->sink->Add(IssueCode::kExtAttributeNotInStream, at,
                     {{"semantic", semantic}, {"value", std::to_string(id)}, {"count", std::to_string(carried)}});
    } else if (named.count(id)) {
      ctx->sink->Add(IssueCode::kExtDuplicateAttributeId, at,
                     {{"semantic", semantic}, {"value", std::to_string(id)}, {"other", named[id]}});
    } else if (stream != nullptr) {
      named[id] = semantic;
      ids[key] = id;
    }
  };
  if (Member(*attributes, "POSITION") == nullptr) ctx->sink->Add(IssueCode::kExtMissingPosition, pointer);
  for (auto it = attributes->begin(); it != attributes->end(); ++it) {
    const std::string semantic = it.key();
    const std::string at = PointerAppend(pointer, semantic);
    uint64_t id = 0;
    const bool is_id = AsUint(it.value(), &id);
    if (semantic == "POSITION") {
      if (!is_id || id != 0) {
        ctx->sink->Add(IssueCode::kExtInvalidAttributeId, at,
                       {{"semantic", semantic}, {"value", ValueForMessage(it.value())}, {"expected", "0"}});
      }
    } else {
      name(semantic, it.value(), at, semantic);
    }
  }
  // Morph targets: "targets", one object per target of the primitive.
  if (const Json* targets = Member(ext, "targets")) {
    const Json* prim_targets = Member(prim, "targets");
    const size_t count = prim_targets != nullptr && prim_targets->is_array() ? prim_targets->size() : 0;
    const std::string tp = PointerAppend(ext_pointer, "targets");
    bool ok = targets->is_array() && targets->size() == count;
    for (size_t t = 0; ok && t < count; ++t) {
      const Json& obj = (*targets)[t];
      const Json& have = (*prim_targets)[t];
      ok = obj.is_object() && have.is_object();
      for (auto it = obj.begin(); ok && it != obj.end(); ++it) ok = Member(have, it.key().c_str()) != nullptr;
    }
    if (!ok) {
      ctx->sink->Add(IssueCode::kExtInvalidTargets, tp,
                     {{"count", std::to_string(count)}, {"value", ValueForMessage(*targets)}});
    } else {
      for (size_t t = 0; t < count; ++t) {
        const Json& obj = (*targets)[t];
        for (auto it = obj.begin(); it != obj.end(); ++it) {
          const std::string key = "targets/" + std::to_string(t) + "/" + it.key();
          name(key, it.value(), PointerAppend(PointerAppend(tp, t), it.key()), key);
        }
      }
    }
  }
  for (size_t k = 0; k < carried; ++k) {
    if (!named.count(k + 1)) {
      ctx->sink->Add(IssueCode::kExtAttributeUnreferenced, pointer,
                     {{"value", std::to_string(k + 1)}, {"kind", AttributeKindName(stream->stats.attributes[k].kind)}});
    }
  }
  return ids;
}

// The extension's bufferView, resolved and checked; false if unusable.
bool ResolveStreamView(RuleContext* ctx, const Json& ext, const std::string& ext_pointer, uint64_t* index) {
  const Json* ref = Member(ext, "bufferView");
  if (ref == nullptr) {
    ctx->sink->Add(IssueCode::kExtMissingBufferView, ext_pointer);
    return false;
  }
  const std::string pointer = PointerAppend(ext_pointer, "bufferView");
  const uint64_t count = CollectionSize(ctx->root, "bufferViews");
  if (!AsUint(*ref, index) || *index >= count) {
    ctx->sink->Add(IssueCode::kExtInvalidBufferView, pointer,
                   {{"value", ValueForMessage(*ref)}, {"count", std::to_string(count)}});
    return false;
  }
  const Json& view = (*Member(ctx->root, "bufferViews"))[size_t(*index)];
  if (!view.is_object()) {
    ctx->sink->Add(IssueCode::kTypeMismatch, PointerAppend("/bufferViews", *index),
                   {{"value", ValueForMessage(view)}, {"type", "object"}});
    return false;
  }
  if (Member(view, "byteStride") != nullptr) {
    ctx->sink->Add(IssueCode::kExtBufferViewByteStride, pointer, {{"bufferView", std::to_string(*index)}});
  }
  if (Member(view, "target") != nullptr) {
    ctx->sink->Add(IssueCode::kExtBufferViewTarget, pointer, {{"bufferView", std::to_string(*index)}});
  }
  return true;
}

// "stream at byte 40 of buffer 0 (byte 1064 of the file); section
// 'connectivity' starts at stream byte 12", for decode failures.
std::string DescribeFailure(const DecodedStream& s, const Status& status) {
  std::string where = "stream at byte " + std::to_string(s.bytes.offset_in_buffer) + " of buffer " +
                      std::to_string(s.bytes.buffer);
  if (s.bytes.file_offset) where += ", byte " + std::to_string(*s.bytes.file_offset) + " of the file";
  if (!s.inspected) return where;
  // Decoder messages start with the name of the part that failed.
  std::string part = status.message().substr(0, status.message().find(':'));
  if (part == "geometry") part = "geometry_tg";
  uint64_t start = 0;
  for (const SectionSize& section : s.stats.sections) {
    if (section.name == part) {
      return where + "; section '" + part + "' starts at stream byte " + std::to_string(start);
    }
    start += section.bytes;
  }
  return where;
}

void ReportDecodeFailure(RuleContext* ctx, const DecodedStream& s, const Status& status, uint64_t view,
                         const std::string& pointer) {
  ctx->sink->Add(IssueCode::kExtStreamDecodeFailed, pointer,
                 {{"bufferView", std::to_string(view)},
                  {"status", StatusCodeName(status.code())},
                  {"detail", status.message()},
                  {"where", DescribeFailure(s, status)}});
}

void RecordStreamInfo(const DecodedStream& s, uint64_t view, CompressedPrimitiveInfo* ci) {
  ci->buffer_view = int64_t(view);
  ci->stream_bytes = s.bytes.size;
  ci->stream_version = s.version;
  ci->inspected = s.inspected;
  ci->decoded = s.decoded;
  if (!s.inspected) return;
  ci->mode = GeometryModeName(s.stats.mode);
  ci->position_bits = s.stats.position_bits;
  ci->vertices = s.stats.num_vertices;
  ci->faces = s.stats.num_faces;
  ci->welded_vertices = s.stats.welded_vertices;
  ci->components = s.stats.components;
  for (const SectionSize& section : s.stats.sections) ci->sections.push_back({section.name, section.bytes});
  if (ci->vertices > 0) ci->bits_per_vertex = 8.0 * double(ci->stream_bytes) / ci->vertices;
  if (ci->faces > 0) ci->bits_per_triangle = 8.0 * double(ci->stream_bytes) / ci->faces;
}

// The extension's "layers": where each layer (control layers, then
// refinement layers) ends in the bufferView.
void CheckLayers(RuleContext* ctx, const Json& ext, const std::string& ext_pointer, const DecodedStream* read) {
  const Json* layers = Member(ext, "layers");
  const bool bspline = read != nullptr && read->inspected && read->stats.mode == GeometryMode::kBspline;
  const size_t stream_layers = bspline ? read->stats.bspline.layer_prefix.size() : 0;
  if (layers == nullptr) {
    if (bspline && stream_layers > 1) {
      ctx->sink->Add(IssueCode::kExtLayersMissing, ext_pointer, {{"count", std::to_string(stream_layers)}});
    }
    return;
  }
  const std::string pointer = PointerAppend(ext_pointer, "layers");
  const std::string length = read != nullptr && read->have_bytes ? std::to_string(read->bytes.size) : "?";
  std::vector<uint64_t> ends;
  bool ok = layers->is_array() && !layers->empty();
  if (ok) {
    for (const Json& e : *layers) {
      uint64_t v = 0;
      if (!AsUint(e, &v) || (!ends.empty() && v <= ends.back()) || v == 0) {
        ok = false;
        break;
      }
      ends.push_back(v);
    }
  }
  if (ok && read != nullptr && read->have_bytes) {
    ok = ends.back() == read->bytes.size && (!bspline || ends.size() == stream_layers);
  }
  if (!ok) {
    ctx->sink->Add(IssueCode::kExtInvalidLayers, pointer, {{"value", ValueForMessage(*layers)}, {"length", length}});
    return;
  }
  if (!bspline || !read->decoded) return;
  // Each prefix decodes, with exactly its number of layers.
  for (size_t k = 0; k + 1 < ends.size(); ++k) {
    DecodeOptions options;
    options.allow_prefix = true;
    auto prefix = Decode(read->bytes.data, size_t(ends[k]), options);
    std::string detail;
    if (!prefix.ok()) {
      detail = prefix.status().ToString();
    } else {
      options.allow_prefix = false;
      options.layers = int(k + 1);
      auto full = Decode(read->bytes.data, read->bytes.size, options);
      if (full.ok() && full->positions != prefix->positions) detail = "it decodes to other positions than layer " +
                                                                      std::to_string(k + 1) + " of the whole stream";
    }
    if (!detail.empty()) {
      ctx->sink->Add(IssueCode::kExtLayerPrefixInvalid, PointerAppend(pointer, k),
                     {{"bytes", std::to_string(ends[k])}, {"layer", std::to_string(k + 1)}, {"detail", detail}});
    }
  }
}

// The primitive's accessors: attributes, indices, morph targets. `stream`
// is null when the stream did not decode. Returns whether both the POSITION
// and the indices accessor have a bufferView (an uncompressed fallback).
bool CheckPrimitiveAccessors(RuleContext* ctx, const Json& prim, const std::string& base, bool points,
                             const DecodedStream* stream, const std::map<std::string, uint64_t>& stream_ids) {
  IssueSink* sink = ctx->sink;
  bool position_view = false, indices_view = false;
  const Json* attributes = Member(prim, "attributes");
  const std::string attributes_pointer = PointerAppend(base, "attributes");
  if (attributes == nullptr) {
    sink->Add(IssueCode::kUndefinedProperty, base, {{"property", "attributes"}});
  } else if (!attributes->is_object()) {
    sink->Add(IssueCode::kTypeMismatch, attributes_pointer,
              {{"value", ValueForMessage(*attributes)}, {"type", "object"}});
  } else {
    if (Member(*attributes, "POSITION") == nullptr) {
      sink->Add(IssueCode::kExtMissingPositionAccessor, attributes_pointer);
    }
    for (auto it = attributes->begin(); it != attributes->end(); ++it) {
      const std::string ref = PointerAppend(attributes_pointer, it.key());
      AccessorFacts a = ReadAccessor(ctx, it.value(), ref);
      if (!a.ok) continue;
      if (stream != nullptr && it.key() == "POSITION") {
        ctx->plan.fills.push_back({a.index, stream, CopyPlan::Role::kPositions, 0});
      } else if (stream != nullptr && stream_ids.count(it.key()) != 0) {
        ctx->plan.fills.push_back({a.index, stream, CopyPlan::Role::kAttribute, stream_ids.at(it.key())});
      }
      if (it.key() == "POSITION") {
        CheckPositionAccessor(ctx, a, ref, stream);
        position_view = a.has_buffer_view;
      } else if (auto id = stream_ids.find(it.key()); id != stream_ids.end()) {
        CheckStreamAttributeAccessor(ctx, a, ref, it.key(), id->second, stream);
      } else {
        CheckVertexCountAccessor(ctx, a, ref, stream);
      }
    }
  }
  if (points) {
    // Points: no indices; the stream's vertices are the points.
    if (Member(prim, "indices") != nullptr) sink->Add(IssueCode::kExtPointsWithIndices, PointerAppend(base, "indices"));
    indices_view = true;
  } else if (const Json* indices = Member(prim, "indices")) {
    const std::string ref = PointerAppend(base, "indices");
    AccessorFacts a = ReadAccessor(ctx, *indices, ref);
    if (a.ok) {
      if (stream != nullptr) ctx->plan.fills.push_back({a.index, stream, CopyPlan::Role::kIndices, 0});
      CheckIndicesAccessor(ctx, a, ref, stream);
      indices_view = a.has_buffer_view;
    }
  } else {
    sink->Add(IssueCode::kExtMissingIndices, base);
  }
  const Json* targets = Member(prim, "targets");
  const std::string targets_pointer = PointerAppend(base, "targets");
  if (targets != nullptr && !targets->is_array()) {
    sink->Add(IssueCode::kTypeMismatch, targets_pointer, {{"value", ValueForMessage(*targets)}, {"type", "array"}});
  } else if (targets != nullptr) {
    for (size_t t = 0; t < targets->size(); ++t) {
      const Json& target = (*targets)[t];
      const std::string target_pointer = PointerAppend(targets_pointer, t);
      if (!target.is_object()) {
        sink->Add(IssueCode::kTypeMismatch, target_pointer, {{"value", ValueForMessage(target)}, {"type", "object"}});
        continue;
      }
      for (auto it = target.begin(); it != target.end(); ++it) {
        const std::string ref = PointerAppend(target_pointer, it.key());
        AccessorFacts a = ReadAccessor(ctx, it.value(), ref);
        if (!a.ok) continue;
        const auto id = stream_ids.find("targets/" + std::to_string(t) + "/" + it.key());
        if (id != stream_ids.end()) {
          if (stream != nullptr) ctx->plan.fills.push_back({a.index, stream, CopyPlan::Role::kAttribute, id->second});
          CheckStreamAttributeAccessor(ctx, a, ref, id->first, id->second, stream);
        } else {
          CheckVertexCountAccessor(ctx, a, ref, stream);
        }
      }
    }
  }
  return position_view && indices_view;
}

}  // namespace

const DecodedStream& DecodeView(RuleContext* ctx, uint64_t view_index) {
  auto known = ctx->views.find(view_index);
  if (known != ctx->views.end()) return *known->second;
  ViewBytes bytes;
  if (!ctx->resources->BufferViewBytes(view_index, &bytes)) {
    ctx->views[view_index] = &ctx->unavailable;
    return ctx->unavailable;
  }
  const auto key = std::make_tuple(bytes.buffer, bytes.offset_in_buffer, uint64_t(bytes.size));
  const bool seen = ctx->streams.count(key) != 0;
  DecodedStream& s = ctx->streams[key];
  ctx->views[view_index] = &s;
  if (seen) return s;
  s.bytes = bytes;
  s.have_bytes = true;
  static const uint8_t kNoBytes[1] = {0};
  const uint8_t* data = s.bytes.data != nullptr ? s.bytes.data : kNoBytes;
  const size_t size = s.bytes.size;
  if (size >= 6 && std::equal(data, data + 4, "SPLM")) {
    s.version = std::to_string(data[4]) + "." + std::to_string(data[5]);
  }
  Result<StreamStats> stats = Inspect(data, size);
  if (!stats.ok()) {
    s.inspect_status = stats.status();
    return s;
  }
  s.inspected = true;
  s.stats = stats.value();
  Result<Mesh> mesh = Decode(data, size);
  if (!mesh.ok()) {
    s.decode_status = mesh.status();
    return s;
  }
  s.decoded = true;
  s.vertices = mesh->num_vertices();
  s.faces = mesh->num_faces();
  for (uint32_t v = 0; v < s.vertices; ++v) {
    for (int k = 0; k < 3; ++k) {
      const float x = mesh->positions[3 * size_t(v) + k];
      s.min[k] = v == 0 ? x : std::min(s.min[k], x);
      s.max[k] = v == 0 ? x : std::max(s.max[k], x);
    }
  }
  for (uint32_t i : mesh->indices) s.max_index = std::max(s.max_index, i);
  FindIndexOutOfRange(mesh.value(), &s);
  s.mesh = std::move(mesh.value());
  return s;
}

void CheckCompressedPrimitive(RuleContext* ctx, uint64_t mesh, uint64_t primitive, const Json& prim,
                              const Json& ext) {
  IssueSink* sink = ctx->sink;
  const std::string base = PointerAppend(PointerAppend(PointerAppend("/meshes", mesh), "primitives"), primitive);
  const std::string ext_pointer = PointerAppend(PointerAppend(base, "extensions"), kExtensionName);
  std::vector<CompressedPrimitiveInfo>& infos = ctx->info->compressed_primitives;
  ++ctx->plan.compressed_primitives;
  infos.emplace_back();
  infos.back().pointer = base;
  if (!ext.is_object()) {
    sink->Add(IssueCode::kExtInvalidExtensionObject, ext_pointer, {{"value", ValueForMessage(ext)}});
    return;
  }
  if (!ctx->ext_used) sink->Add(IssueCode::kExtUndeclaredExtension, ext_pointer);

  // The extension object.
  const Json* mode = Member(ext, "mode");
  if (mode != nullptr && !mode->is_string()) {
    sink->Add(IssueCode::kExtInvalidMode, PointerAppend(ext_pointer, "mode"), {{"value", ValueForMessage(*mode)}});
  }

  // The primitive's mode: triangles, or points (a stream without faces).
  bool points = false;
  if (const Json* prim_mode = Member(prim, "mode")) {
    uint64_t m = 0;
    points = AsUint(*prim_mode, &m) && m == 0;
    if (!points && m != kTriangles) {
      sink->Add(IssueCode::kExtPrimitiveNotTriangles, PointerAppend(base, "mode"),
                {{"value", ValueForMessage(*prim_mode)}});
    }
  }

  // The stream.
  const DecodedStream* read = nullptr;  // set when the view resolved
  uint64_t view = 0;
  if (ResolveStreamView(ctx, ext, ext_pointer, &view)) {
    read = &DecodeView(ctx, view);
    ctx->plan.stream_views.insert(view);
    const std::string view_pointer = PointerAppend(ext_pointer, "bufferView");
    if (read->have_bytes && !read->inspected) ReportDecodeFailure(ctx, *read, read->inspect_status, view, view_pointer);
    if (read->inspected && !read->decoded) ReportDecodeFailure(ctx, *read, read->decode_status, view, view_pointer);
    if (read->index_out_of_range) {
      sink->Add(IssueCode::kExtDecodedIndexOutOfRange, view_pointer,
                {{"index", std::to_string(read->bad_index_position)},
                 {"value", std::to_string(read->bad_index_value)},
                 {"vertices", std::to_string(read->vertices)}});
    }
    RecordStreamInfo(*read, view, &infos.back());
  }
  if (mode != nullptr && mode->is_string()) {
    const std::string& m = mode->get_ref<const std::string&>();
    const char* stream_mode = read != nullptr && read->inspected ? GeometryModeName(read->stats.mode) : "unknown";
    if (m != "tg" && m != "bspline") {
      sink->Add(IssueCode::kExtUnknownMode, PointerAppend(ext_pointer, "mode"),
                {{"mode", m}, {"stream_mode", stream_mode}});
    } else if (read != nullptr && read->inspected && m != stream_mode) {
      sink->Add(IssueCode::kExtModeMismatch, PointerAppend(ext_pointer, "mode"),
                {{"mode", m}, {"stream_mode", stream_mode}});
    }
  }
  CheckLayers(ctx, ext, ext_pointer, read);
  const std::map<std::string, uint64_t> stream_ids =
      CheckExtensionAttributes(ctx, prim, ext, ext_pointer, read != nullptr && read->inspected ? read : nullptr);

  const DecodedStream* decoded = read != nullptr && read->decoded ? read : nullptr;
  if (points && decoded != nullptr && decoded->faces > 0) {
    sink->Add(IssueCode::kExtPointsWithFaces, PointerAppend(ext_pointer, "bufferView"),
              {{"faces", std::to_string(decoded->faces)}});
  }
  const bool has_fallback = CheckPrimitiveAccessors(ctx, prim, base, points, decoded, stream_ids);
  if (decoded != nullptr && !decoded->index_out_of_range) {
    ctx->plan.decoded_primitives.emplace_back(mesh, primitive);
  }
  infos.back().has_fallback = has_fallback;
}

}  // namespace splinemesh::validator
