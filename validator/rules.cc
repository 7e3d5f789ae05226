// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// Document-level rules: the asset info, extensionsUsed / extensionsRequired,
// and the walk over meshes and primitives that finds the compressed ones.
#include <cstdio>

#include "rules.h"

namespace splinemesh::validator {

namespace {

// Reads a top-level array of strings (extensionsUsed, extensionsRequired),
// reporting entries of other types. Sets *index to the position of the
// extension name, and returns whether it is there.
bool ReadExtensionList(const Json& root, const char* key, IssueSink* sink, std::vector<std::string>* names,
                       uint64_t* index) {
  const Json* list = Member(root, key);
  if (list == nullptr) return false;
  const std::string pointer = PointerAppend("", key);
  if (!list->is_array()) {
    sink->Add(IssueCode::kTypeMismatch, pointer, {{"value", ValueForMessage(*list)}, {"type", "array"}});
    return false;
  }
  bool found = false;
  for (size_t i = 0; i < list->size(); ++i) {
    const Json& name = (*list)[i];
    if (!name.is_string()) {
      sink->Add(IssueCode::kTypeMismatch, PointerAppend(pointer, i),
                {{"value", ValueForMessage(name)}, {"type", "string"}});
      continue;
    }
    names->push_back(name.get<std::string>());
    if (!found && names->back() == kExtensionName) {
      found = true;
      *index = i;
    }
  }
  return found;
}

void ReadAsset(const Json& root, AssetInfo* info) {
  const Json* asset = Member(root, "asset");
  if (asset == nullptr || !asset->is_object()) return;
  auto str = [&](const char* key, std::string* out) {
    const Json* v = Member(*asset, key);
    if (v != nullptr && v->is_string()) *out = v->get<std::string>();
  };
  str("version", &info->version);
  str("minVersion", &info->min_version);
  str("generator", &info->generator);
}

// An array member that must be an array if present; null when absent or wrong.
const Json* ArrayMember(const Json& obj, const std::string& obj_pointer, const char* key, IssueSink* sink) {
  const Json* v = Member(obj, key);
  if (v != nullptr && !v->is_array()) {
    sink->Add(IssueCode::kTypeMismatch, PointerAppend(obj_pointer, key),
              {{"value", ValueForMessage(*v)}, {"type", "array"}});
    return nullptr;
  }
  return v;
}

}  // namespace

void CheckDocument(const Json& root, Resources* resources, IssueSink* sink, AssetInfo* info,
                   const GltfInput* input, DecodedCopy* copy) {
  RuleContext ctx(root, resources, sink, info);
  ReadAsset(root, info);
  uint64_t required_index = 0;
  ctx.ext_used = ReadExtensionList(root, "extensionsUsed", sink, &info->extensions_used, &ctx.ext_used_index);
  ctx.ext_required = ReadExtensionList(root, "extensionsRequired", sink, &info->extensions_required, &required_index);

  if (const Json* meshes = ArrayMember(root, "", "meshes", sink)) {
    for (size_t m = 0; m < meshes->size(); ++m) {
      const Json& mesh = (*meshes)[m];
      const std::string mesh_pointer = PointerAppend("/meshes", m);
      if (!mesh.is_object()) {
        sink->Add(IssueCode::kTypeMismatch, mesh_pointer, {{"value", ValueForMessage(mesh)}, {"type", "object"}});
        continue;
      }
      const Json* primitives = ArrayMember(mesh, mesh_pointer, "primitives", sink);
      if (primitives == nullptr) {
        if (Member(mesh, "primitives") == nullptr) {
          sink->Add(IssueCode::kUndefinedProperty, mesh_pointer, {{"property", "primitives"}});
        }
        continue;
      }
      for (size_t p = 0; p < primitives->size(); ++p) {
        const Json& prim = (*primitives)[p];
        const std::string prim_pointer = PointerAppend(PointerAppend(mesh_pointer, "primitives"), p);
        if (!prim.is_object()) {
          sink->Add(IssueCode::kTypeMismatch, prim_pointer, {{"value", ValueForMessage(prim)}, {"type", "object"}});
          continue;
        }
        ++info->primitives_count;
        const Json* extensions = Member(prim, "extensions");
        if (extensions == nullptr) continue;
        if (!extensions->is_object()) {
          sink->Add(IssueCode::kTypeMismatch, PointerAppend(prim_pointer, "extensions"),
                    {{"value", ValueForMessage(*extensions)}, {"type", "object"}});
          continue;
        }
        if (const Json* ext = Member(*extensions, kExtensionName)) {
          ctx.any_use = true;
          CheckCompressedPrimitive(&ctx, m, p, prim, *ext);
        }
      }
    }
  }

  if (ctx.any_use && !ctx.ext_required && !ctx.accessor_without_fallback.empty()) {
    sink->Add(IssueCode::kExtNotRequired, Member(root, "extensionsRequired") ? "/extensionsRequired" : "",
              {{"accessor", ctx.accessor_without_fallback}});
  }
  if (ctx.ext_used && !ctx.any_use) {
    sink->Add(IssueCode::kExtUnusedExtension, PointerAppend("/extensionsUsed", ctx.ext_used_index));
  }
  if (copy != nullptr && input != nullptr) BuildDecodedCopy(root, *input, ctx.plan, copy);
}

std::string FormatDouble(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    double back = 0;
    if (std::sscanf(buf, "%lf", &back) == 1 && back == v) break;
  }
  return buf;
}

std::string FormatFloat(float v) {
  char buf[40];
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, double(v));
    float back = 0;
    if (std::sscanf(buf, "%f", &back) == 1 && back == v) break;
  }
  return buf;
}

}  // namespace splinemesh::validator
