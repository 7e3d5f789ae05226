// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "decoded_copy.h"

#include <cstring>
#include <map>

#include "rules.h"

namespace splinemesh::validator {

namespace {

constexpr uint64_t kArrayBuffer = 34962, kElementArrayBuffer = 34963;

uint64_t GltfComponentType(ComponentType t) {
  switch (t) {
    case ComponentType::kFloat: return 5126;
    case ComponentType::kInt8: return 5120;
    case ComponentType::kUint8: return 5121;
    case ComponentType::kInt16: return 5122;
    case ComponentType::kUint16: return 5123;
    case ComponentType::kUint32: return 5125;
  }
  return 0;
}

int ComponentBytes(uint64_t component_type) {
  switch (component_type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: return 0;
  }
}

int TypeComponents(const std::string& type) {
  static const std::map<std::string, int> kComponents = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}};
  const auto it = kComponents.find(type);
  return it == kComponents.end() ? 0 : it->second;
}

// Writes `v`, exactly a value of `component_type`, little-endian at `out`.
void PutComponent(double v, uint64_t component_type, uint8_t* out) {
  switch (component_type) {
    case 5120: { const int8_t x = int8_t(v); std::memcpy(out, &x, 1); break; }
    case 5121: { const uint8_t x = uint8_t(v); std::memcpy(out, &x, 1); break; }
    case 5122: { const int16_t x = int16_t(v); std::memcpy(out, &x, 2); break; }
    case 5123: { const uint16_t x = uint16_t(v); std::memcpy(out, &x, 2); break; }
    case 5125: { const uint32_t x = uint32_t(v); std::memcpy(out, &x, 4); break; }
    case 5126: { const float x = float(v); std::memcpy(out, &x, 4); break; }
    default: break;
  }
}

// The accessor's declared count, type and component type, when they are
// well-formed and it has no data of its own.
bool ReadFillable(const Json& accessor, uint64_t* count, int* components, uint64_t* component_type) {
  // An accessor with a byteOffset (but no bufferView) keeps its fault for the
  // Khronos validator to see.
  if (!accessor.is_object() || accessor.contains("bufferView") || accessor.contains("sparse") ||
      accessor.contains("byteOffset")) {
    return false;
  }
  const Json* c = Member(accessor, "count");
  const Json* t = Member(accessor, "type");
  const Json* ct = Member(accessor, "componentType");
  if (c == nullptr || t == nullptr || ct == nullptr || !t->is_string()) return false;
  if (!AsUint(*c, count) || !AsUint(*ct, component_type) || *count == 0) return false;
  *components = TypeComponents(t->get<std::string>());
  return *components > 0 && ComponentBytes(*component_type) > 0;
}

// The decoded values of one fill in the accessor's format, or false when they
// do not fit it (the rules report why).
bool FillValues(const CopyPlan::Fill& f, uint64_t count, int components, uint64_t component_type,
                std::vector<double>* values) {
  const Mesh& mesh = f.stream->mesh;
  switch (f.role) {
    case CopyPlan::Role::kPositions:
      if (component_type != 5126 || components != 3 || count != mesh.num_vertices()) return false;
      values->assign(mesh.positions.begin(), mesh.positions.end());
      return true;
    case CopyPlan::Role::kIndices: {
      if (components != 1 || count != mesh.indices.size()) return false;
      const uint64_t limit = component_type == 5121 ? 0xFFu : component_type == 5123 ? 0xFFFFu : 0xFFFFFFFFu;
      if (component_type != 5121 && component_type != 5123 && component_type != 5125) return false;
      if (f.stream->max_index > limit) return false;
      values->assign(mesh.indices.begin(), mesh.indices.end());
      return true;
    }
    case CopyPlan::Role::kAttribute: {
      if (f.attribute_id == 0 || f.attribute_id > mesh.attributes.size()) return false;
      const MeshAttribute& a = mesh.attributes[f.attribute_id - 1];
      if (count != mesh.num_vertices() || GltfComponentType(a.type) != component_type ||
          a.components != components || a.values.size() != count * uint64_t(components)) {
        return false;
      }
      *values = a.values;
      return true;
    }
  }
  return false;
}

// A URI that no buffer or image of `root` uses.
std::string FreshUri(const Json& root) {
  const std::vector<std::string> taken = ExternalUris(root);
  std::string uri = "splinemesh-decoded.bin";
  for (int k = 2; std::find(taken.begin(), taken.end(), uri) != taken.end(); ++k) {
    uri = "splinemesh-decoded-" + std::to_string(k) + ".bin";
  }
  return uri;
}

void EraseName(Json* list, const std::string& name) {
  if (list == nullptr || !list->is_array()) return;
  for (size_t i = list->size(); i-- > 0;) {
    if ((*list)[i].is_string() && (*list)[i].get<std::string>() == name) list->erase(i);
  }
}

void AppendLe32(uint32_t v, std::vector<uint8_t>* out) {
  for (int k = 0; k < 4; ++k) out->push_back(uint8_t(v >> (8 * k)));
}

std::vector<uint8_t> MakeGlb(const std::string& json, const GltfInput& input) {
  std::string chunk = json;
  while (chunk.size() % 4 != 0) chunk.push_back(' ');
  size_t bin = input.has_bin ? input.bin_size : 0;
  const size_t bin_padded = (bin + 3) / 4 * 4;
  const size_t total = 12 + 8 + chunk.size() + (input.has_bin ? 8 + bin_padded : 0);
  std::vector<uint8_t> out;
  out.reserve(total);
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  AppendLe32(2, &out);
  AppendLe32(uint32_t(total), &out);
  AppendLe32(uint32_t(chunk.size()), &out);
  out.insert(out.end(), {'J', 'S', 'O', 'N'});
  out.insert(out.end(), chunk.begin(), chunk.end());
  if (input.has_bin) {
    AppendLe32(uint32_t(bin_padded), &out);
    out.insert(out.end(), {'B', 'I', 'N', 0});
    if (bin > 0) out.insert(out.end(), input.bin, input.bin + bin);
    out.resize(total, 0);
  }
  return out;
}

}  // namespace

std::vector<std::string> ExternalUris(const Json& root) {
  std::vector<std::string> uris;
  if (!root.is_object()) return uris;
  for (const char* collection : {"buffers", "images"}) {
    const Json* list = Member(root, collection);
    if (list == nullptr || !list->is_array()) continue;
    for (const Json& item : *list) {
      const Json* uri = item.is_object() ? Member(item, "uri") : nullptr;
      if (uri == nullptr || !uri->is_string()) continue;
      const std::string& u = uri->get_ref<const std::string&>();
      if (u.compare(0, 5, "data:") != 0) uris.push_back(u);
    }
  }
  return uris;
}

void BuildDecodedCopy(const Json& root, const GltfInput& input, const CopyPlan& plan, DecodedCopy* out) {
  *out = DecodedCopy();
  out->stream_views = plan.stream_views;
  if (plan.decoded_primitives.empty() || !root.is_object()) return;
  // Built aside and moved in whole, so that a failure leaves no half copy.
  DecodedCopy copy;
  copy.stream_views = plan.stream_views;
  Json doc = root;
  Json& accessors = doc["accessors"];
  Json& views = doc["bufferViews"];
  Json& buffers = doc["buffers"];
  if (views.is_null()) views = Json::array();
  if (buffers.is_null()) buffers = Json::array();
  if (!accessors.is_array() || !views.is_array() || !buffers.is_array()) return;
  const uint64_t buffer_index = buffers.size();

  std::set<uint64_t> filled;
  for (const CopyPlan::Fill& f : plan.fills) {
    if (f.accessor >= accessors.size() || filled.count(f.accessor) != 0) continue;
    Json& accessor = accessors[f.accessor];
    uint64_t count = 0, component_type = 0;
    int components = 0;
    std::vector<double> values;
    if (!ReadFillable(accessor, &count, &components, &component_type) ||
        !FillValues(f, count, components, component_type, &values)) {
      continue;
    }
    filled.insert(f.accessor);
    // Vertex attributes are 4-byte aligned per element (glTF 2.0 3.6.2.4).
    const int bytes = ComponentBytes(component_type);
    const size_t element = size_t(bytes) * components;
    const bool vertex = f.role != CopyPlan::Role::kIndices;
    const size_t stride = vertex ? (element + 3) / 4 * 4 : element;
    while (copy.buffer.size() % 4 != 0) copy.buffer.push_back(0);
    const size_t start = copy.buffer.size();
    const size_t length = stride * (count - 1) + element;
    copy.buffer.resize(start + length, 0);
    for (uint64_t i = 0; i < count; ++i) {
      for (int c = 0; c < components; ++c) {
        PutComponent(values[i * components + c], component_type, &copy.buffer[start + i * stride + c * bytes]);
      }
    }
    Json view = {{"buffer", buffer_index}, {"byteOffset", start}, {"byteLength", length},
                 {"target", vertex ? kArrayBuffer : kElementArrayBuffer}};
    if (stride != element) view["byteStride"] = stride;
    const std::string accessor_pointer = PointerAppend("/accessors", f.accessor);
    copy.pointer_map.emplace_back(PointerAppend("/bufferViews", views.size()), accessor_pointer);
    accessor["bufferView"] = views.size();
    views.push_back(std::move(view));
  }

  for (const auto& [m, p] : plan.decoded_primitives) {
    Json& prim = doc["meshes"][m]["primitives"][p];
    Json& extensions = prim["extensions"];
    extensions.erase(kExtensionName);
    if (extensions.empty()) prim.erase("extensions");
  }
  if (plan.decoded_primitives.size() == plan.compressed_primitives) {
    EraseName(doc.contains("extensionsUsed") ? &doc["extensionsUsed"] : nullptr, kExtensionName);
    EraseName(doc.contains("extensionsRequired") ? &doc["extensionsRequired"] : nullptr, kExtensionName);
    if (doc.contains("extensionsUsed") && doc["extensionsUsed"].empty()) doc.erase("extensionsUsed");
    if (doc.contains("extensionsRequired") && doc["extensionsRequired"].empty()) doc.erase("extensionsRequired");
  }
  if (!copy.buffer.empty()) {
    while (copy.buffer.size() % 4 != 0) copy.buffer.push_back(0);
    copy.buffer_uri = FreshUri(root);
    buffers.push_back({{"uri", copy.buffer_uri}, {"byteLength", copy.buffer.size()}});
    copy.buffer_pointer = PointerAppend("/buffers", buffer_index);
  }
  if (views.empty()) doc.erase("bufferViews");
  if (buffers.empty()) doc.erase("buffers");
  const std::string json = doc.dump(-1, ' ', false, Json::error_handler_t::replace);
  copy.file = input.is_glb ? MakeGlb(json, input) : std::vector<uint8_t>(json.begin(), json.end());
  copy.rewritten = true;
  *out = std::move(copy);
}

}  // namespace splinemesh::validator
