// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "gltf_transcode.h"

#include "geometry_choice.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "gltf_io.h"

namespace splinemesh {

namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string PrimName(int m, int p) { return "mesh " + std::to_string(m) + " primitive " + std::to_string(p); }

bool AnyPrimitiveUses(const tinygltf::Model& m, const std::string& ext) {
  for (const auto& mesh : m.meshes) {
    for (const auto& p : mesh.primitives) {
      if (p.extensions.count(ext)) return true;
    }
  }
  return false;
}

// Copies the bytes of a bufferView (bounds-checked).
Result<std::vector<uint8_t>> ViewBytes(const tinygltf::Model& m, int view) {
  if (view < 0 || size_t(view) >= m.bufferViews.size()) return InvalidArgument("bufferView " + std::to_string(view) + " does not exist");
  const tinygltf::BufferView& v = m.bufferViews[view];
  if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) return InvalidArgument("bufferView " + std::to_string(view) + " has no buffer");
  const auto& data = m.buffers[v.buffer].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
    return InvalidArgument("bufferView " + std::to_string(view) + " exceeds its buffer");
  }
  return std::vector<uint8_t>(data.begin() + v.byteOffset, data.begin() + v.byteOffset + v.byteLength);
}

int ExtensionBufferView(const tinygltf::Value& ext) {
  if (!ext.IsObject() || !ext.Has("bufferView") || !ext.Get("bufferView").IsInt()) return -1;
  return ext.Get("bufferView").Get<int>();
}

std::vector<uint8_t> IndexBytes(const std::vector<uint32_t>& indices, int component_type) {
  std::vector<uint8_t> out(indices.size() * (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ? 4 : 2));
  for (size_t i = 0; i < indices.size(); ++i) {
    if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      std::memcpy(&out[4 * i], &indices[i], 4);
    } else {
      const uint16_t v = uint16_t(indices[i]);
      std::memcpy(&out[2 * i], &v, 2);
    }
  }
  return out;
}

int IndexType(uint32_t num_vertices) {
  // glTF forbids the largest value of the index type, so u16 covers 65535 vertices.
  return num_vertices <= 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

std::vector<uint8_t> FloatBytes(const std::vector<float>& f) {
  std::vector<uint8_t> out(f.size() * 4);
  if (!f.empty()) std::memcpy(out.data(), f.data(), out.size());
  return out;
}

void SetPositionAccessor(tinygltf::Accessor* a, const std::vector<float>& positions) {
  a->bufferView = -1;
  a->byteOffset = 0;
  a->componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a->type = TINYGLTF_TYPE_VEC3;
  a->normalized = false;
  a->count = positions.size() / 3;
  a->sparse.isSparse = false;
  ComputeMinMax(positions, 3, &a->minValues, &a->maxValues);
}

// ------------------------------------------------------------- attributes

// glTF component type <-> the stream's.
bool StreamComponentType(int gltf, ComponentType* out) {
  switch (gltf) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: *out = ComponentType::kFloat; return true;
    case TINYGLTF_COMPONENT_TYPE_BYTE: *out = ComponentType::kInt8; return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: *out = ComponentType::kUint8; return true;
    case TINYGLTF_COMPONENT_TYPE_SHORT: *out = ComponentType::kInt16; return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: *out = ComponentType::kUint16; return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: *out = ComponentType::kUint32; return true;
    default: return false;
  }
}

int GltfComponentType(ComponentType t) {
  switch (t) {
    case ComponentType::kFloat: return TINYGLTF_COMPONENT_TYPE_FLOAT;
    case ComponentType::kInt8: return TINYGLTF_COMPONENT_TYPE_BYTE;
    case ComponentType::kUint8: return TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    case ComponentType::kInt16: return TINYGLTF_COMPONENT_TYPE_SHORT;
    case ComponentType::kUint16: return TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    case ComponentType::kUint32: return TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  }
  return 0;
}

AttributeKind KindOf(const std::string& semantic) {
  auto starts = [&](const char* p) { return semantic.rfind(p, 0) == 0; };
  if (semantic == "NORMAL") return AttributeKind::kNormal;
  if (semantic == "TANGENT") return AttributeKind::kTangent;
  if (starts("TEXCOORD_")) return AttributeKind::kTexcoord;
  if (starts("COLOR_")) return AttributeKind::kColor;
  if (starts("JOINTS_")) return AttributeKind::kJoints;
  if (starts("WEIGHTS_")) return AttributeKind::kWeights;
  return AttributeKind::kGeneric;
}

int BitsOf(AttributeKind kind, const AttributeBits& b) {
  switch (kind) {
    case AttributeKind::kNormal: return b.normal;
    case AttributeKind::kTangent: return b.tangent;
    case AttributeKind::kTexcoord: return b.texcoord;
    case AttributeKind::kColor: return b.color;
    case AttributeKind::kWeights: return b.weights;
    default: return b.generic;
  }
}

// Dense accessor bytes -> exact values.
std::vector<double> BytesToValues(const std::vector<uint8_t>& bytes, ComponentType t) {
  const size_t size = size_t(ComponentSize(GltfComponentType(t)));
  std::vector<double> out(bytes.size() / size);
  for (size_t i = 0; i < out.size(); ++i) {
    const uint8_t* p = &bytes[i * size];
    switch (t) {
      case ComponentType::kFloat: { float f; std::memcpy(&f, p, 4); out[i] = f; break; }
      case ComponentType::kInt8: out[i] = double(int8_t(p[0])); break;
      case ComponentType::kUint8: out[i] = double(p[0]); break;
      case ComponentType::kInt16: { int16_t v; std::memcpy(&v, p, 2); out[i] = v; break; }
      case ComponentType::kUint16: { uint16_t v; std::memcpy(&v, p, 2); out[i] = v; break; }
      case ComponentType::kUint32: { uint32_t v; std::memcpy(&v, p, 4); out[i] = v; break; }
    }
  }
  return out;
}

std::vector<uint8_t> ValuesToBytes(const std::vector<double>& values, ComponentType t) {
  const size_t size = size_t(ComponentSize(GltfComponentType(t)));
  std::vector<uint8_t> out(values.size() * size);
  for (size_t i = 0; i < values.size(); ++i) {
    uint8_t* p = &out[i * size];
    const double x = values[i];
    switch (t) {
      case ComponentType::kFloat: { const float f = float(x); std::memcpy(p, &f, 4); break; }
      case ComponentType::kInt8: p[0] = uint8_t(int8_t(x)); break;
      case ComponentType::kUint8: p[0] = uint8_t(x); break;
      case ComponentType::kInt16: { const int16_t v = int16_t(x); std::memcpy(p, &v, 2); break; }
      case ComponentType::kUint16: { const uint16_t v = uint16_t(x); std::memcpy(p, &v, 2); break; }
      case ComponentType::kUint32: { const uint32_t v = uint32_t(x); std::memcpy(p, &v, 4); break; }
    }
  }
  return out;
}

// An attribute accessor as a stream attribute in decoded order (`order`:
// decoded vertex -> accessor element); false (with `why`) if the stream
// cannot carry it.
bool ToStreamAttribute(const tinygltf::Model& in, int acc, const std::string& semantic, const AttributeBits& bits,
                       const std::vector<uint32_t>& order, MeshAttribute* out, std::string* why) {
  const tinygltf::Accessor& a = in.accessors[acc];
  const int n = ComponentCount(a.type);
  if (a.type != TINYGLTF_TYPE_SCALAR && a.type != TINYGLTF_TYPE_VEC2 && a.type != TINYGLTF_TYPE_VEC3 &&
      a.type != TINYGLTF_TYPE_VEC4) {
    *why = semantic + " is a matrix accessor";
    return false;
  }
  if (!StreamComponentType(a.componentType, &out->type)) {
    *why = semantic + " has component type " + std::to_string(a.componentType);
    return false;
  }
  Result<std::vector<uint8_t>> bytes = ReadAccessorBytes(in, acc);
  if (!bytes.ok()) {
    *why = semantic + ": " + bytes.status().message();
    return false;
  }
  const std::vector<double> values = BytesToValues(*bytes, out->type);
  out->kind = KindOf(semantic);
  out->normalized = a.normalized && out->type != ComponentType::kFloat;
  out->components = n;
  out->bits = out->type == ComponentType::kFloat ? BitsOf(out->kind, bits) : 0;
  // Normals and tangents are octahedral from 2 bits; other floats 1..24.
  out->values.resize(order.size() * size_t(n));
  for (size_t i = 0; i < order.size(); ++i) {
    for (int j = 0; j < n; ++j) out->values[i * n + j] = values[size_t(order[i]) * n + j];
  }
  if (out->type == ComponentType::kFloat) {
    for (double x : out->values) {
      if (!std::isfinite(x)) {
        *why = semantic + " has a value that is not finite";
        return false;
      }
    }
  }
  return true;
}

// ------------------------------------------------------------------ decoding

// Writes decoded positions and indices into the primitive's accessors.
void StoreDecoded(tinygltf::Model* out, tinygltf::Primitive* prim, const std::vector<float>& positions,
                  const std::vector<uint32_t>& indices, PendingData* pending) {
  tinygltf::Accessor& pa = out->accessors[prim->attributes.at("POSITION")];
  SetPositionAccessor(&pa, positions);
  pending->accessors[prim->attributes.at("POSITION")] = {FloatBytes(positions), TINYGLTF_TARGET_ARRAY_BUFFER};
  if (prim->mode == TINYGLTF_MODE_POINTS) return;  // points: the decoded vertices, no indices
  tinygltf::Accessor& ia = out->accessors[prim->indices];
  ia.bufferView = -1;
  ia.byteOffset = 0;
  ia.type = TINYGLTF_TYPE_SCALAR;
  ia.normalized = false;
  ia.sparse.isSparse = false;
  ia.componentType = IndexType(uint32_t(positions.size() / 3));
  ia.count = indices.size();
  ia.minValues.clear();
  ia.maxValues.clear();
  pending->accessors[prim->indices] = {IndexBytes(indices, ia.componentType), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER};
}

Status DecodeOurPrimitive(const tinygltf::Model& in, tinygltf::Model* out, int mi, int pi, int layers,
                          size_t prefix_bytes, PendingData* pending, PrimitiveReport* rep,
                          std::vector<std::string>* notes) {
  tinygltf::Primitive& prim = out->meshes[mi].primitives[pi];
  const std::string name = PrimName(mi, pi);
  const int view = ExtensionBufferView(prim.extensions.at(kExtensionName));
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ViewBytes(in, view));
  const auto t0 = Clock::now();
  DecodeOptions dopt;
  dopt.layers = layers;
  size_t size = bytes.size();
  if (prefix_bytes > 0 && prefix_bytes < size) {
    // What a progressive loader has after fetching the first bytes of the
    // bufferView: mode bspline decodes the layers they hold; mode tg is not
    // progressive and decodes whole.
    auto stats = Inspect(bytes.data(), bytes.size());
    if (stats.ok() && stats->mode == GeometryMode::kBspline) {
      dopt.allow_prefix = true;
      size = prefix_bytes;
      notes->push_back(name + ": decoded from the first " + std::to_string(prefix_bytes) + " of " +
                       std::to_string(bytes.size()) + " stream bytes");
    } else {
      notes->push_back(name + ": mode tg is not progressive; decoded the whole stream");
    }
  }
  Result<Mesh> mesh = Decode(bytes.data(), size, dopt);
  const auto t1 = Clock::now();
  if (!mesh.ok()) return Status(mesh.status().code(), name + ": " + mesh.status().message());
  if (!prim.attributes.count("POSITION")) return InvalidArgument(name + ": the extension needs a POSITION attribute");
  if (prim.mode == TINYGLTF_MODE_POINTS) {
    // Points: a stream without faces, and no indices.
    if (mesh->num_faces() > 0) return InvalidArgument(name + ": a points primitive whose stream has faces");
    if (prim.indices >= 0) return InvalidArgument(name + ": a points primitive with the extension has no indices");
  } else if (prim.indices < 0 || size_t(prim.indices) >= out->accessors.size()) {
    return InvalidArgument(name + ": the extension needs an indices accessor");
  }
  if (size_t(prim.attributes.at("POSITION")) >= out->accessors.size()) return InvalidArgument(name + ": bad POSITION accessor");
  // The attributes the stream carries (ids 1..), then the accessors.
  std::map<std::string, int> stream_ids;
  const tinygltf::Value& ext = prim.extensions.at(kExtensionName);
  if (ext.Has("attributes") && ext.Get("attributes").IsObject()) {
    const tinygltf::Value& atts = ext.Get("attributes");
    for (const std::string& key : atts.Keys()) {
      const tinygltf::Value& id = atts.Get(key);
      if (key == "POSITION") continue;
      if (!id.IsInt() || id.Get<int>() < 1 || size_t(id.Get<int>()) > mesh->attributes.size()) {
        return InvalidArgument(name + ": attribute " + key + " has no attribute in the stream");
      }
      if (!prim.attributes.count(key)) {
        return InvalidArgument(name + ": the stream's attribute " + key + " is not an attribute of the primitive");
      }
      stream_ids[key] = id.Get<int>();
    }
  }
  // Morph targets' stream ids, per target.
  std::vector<std::map<std::string, int>> target_ids(prim.targets.size());
  if (ext.Has("targets") && ext.Get("targets").IsArray()) {
    const tinygltf::Value& list = ext.Get("targets");
    if (list.ArrayLen() != prim.targets.size()) {
      return InvalidArgument(name + ": the extension's targets do not match the primitive's morph targets");
    }
    for (size_t t = 0; t < list.ArrayLen(); ++t) {
      const tinygltf::Value& obj = list.Get(int(t));
      if (!obj.IsObject()) return InvalidArgument(name + ": a target of the extension is not an object");
      for (const std::string& key : obj.Keys()) {
        const tinygltf::Value& id = obj.Get(key);
        if (!id.IsInt() || id.Get<int>() < 1 || size_t(id.Get<int>()) > mesh->attributes.size() ||
            !prim.targets[t].count(key)) {
          return InvalidArgument(name + ": target " + std::to_string(t) + " attribute " + key +
                                 " has no attribute in the stream");
        }
        target_ids[t][key] = id.Get<int>();
      }
    }
  }
  // One accessor: from the stream (id > 0) or as stored.
  auto load = [&](const std::string& semantic, int acc, int id) -> Status {
    if (acc < 0 || size_t(acc) >= out->accessors.size()) return InvalidArgument(name + ": bad " + semantic + " accessor");
    tinygltf::Accessor& a = out->accessors[acc];
    if (id <= 0) {
      if (a.count != mesh->num_vertices()) {
        return InvalidArgument(name + ": attribute " + semantic + " does not have one value per decoded vertex");
      }
      return Status::Ok();
    }
    const MeshAttribute& d = mesh->attributes[size_t(id - 1)];
    ComponentType t;
    if (!StreamComponentType(a.componentType, &t) || t != d.type || ComponentCount(a.type) != d.components ||
        a.normalized != d.normalized) {
      return InvalidArgument(name + ": the " + semantic + " accessor does not describe the stream's attribute");
    }
    a.bufferView = -1;
    a.byteOffset = 0;
    a.sparse.isSparse = false;
    a.count = mesh->num_vertices();
    pending->accessors[acc] = {ValuesToBytes(d.values, d.type), TINYGLTF_TARGET_ARRAY_BUFFER};
    return Status::Ok();
  };
  for (const auto& [semantic, acc] : prim.attributes) {
    if (semantic == "POSITION") continue;
    auto it = stream_ids.find(semantic);
    SM_RETURN_IF_ERROR(load(semantic, acc, it == stream_ids.end() ? 0 : it->second));
  }
  for (size_t t = 0; t < prim.targets.size(); ++t) {
    for (const auto& [semantic, acc] : prim.targets[t]) {
      auto it = target_ids[t].find(semantic);
      SM_RETURN_IF_ERROR(load("target " + std::to_string(t) + " " + semantic, acc,
                              it == target_ids[t].end() ? 0 : it->second));
    }
  }
  StoreDecoded(out, &prim, mesh->positions, mesh->indices, pending);
  prim.extensions.erase(kExtensionName);
  rep->mesh = mi;
  rep->primitive = pi;
  rep->vertices = mesh->num_vertices();
  rep->faces = mesh->num_faces();
  rep->stream_bytes = bytes.size();
  rep->decode_ms = Ms(t0, t1);
  return Status::Ok();
}

// Converts the values of a Draco attribute to the layout of a glTF accessor.
Status CopyDracoAttribute(const draco::Mesh& dm, const draco::PointAttribute& att, const tinygltf::Accessor& acc,
                          std::vector<uint8_t>* out) {
  const int ncomp = ComponentCount(acc.type), csize = ComponentSize(acc.componentType);
  if (ncomp == 0 || csize == 0 || att.num_components() != ncomp) {
    return InvalidArgument("Draco attribute does not match its accessor");
  }
  out->assign(size_t(dm.num_points()) * size_t(ncomp * csize), 0);
  for (draco::PointIndex p(0); p < dm.num_points(); ++p) {
    const draco::AttributeValueIndex avi = att.mapped_index(p);
    uint8_t* dst = &(*out)[size_t(p.value()) * size_t(ncomp * csize)];
    if (acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      att.ConvertValue<float>(avi, ncomp, reinterpret_cast<float*>(dst));
      continue;
    }
    // Integer accessors: copy the stored integers (normalized or not) when
    // the Draco type matches, else convert.
    switch (acc.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: att.ConvertValue<uint8_t>(avi, ncomp, dst); break;
      case TINYGLTF_COMPONENT_TYPE_BYTE: att.ConvertValue<int8_t>(avi, ncomp, reinterpret_cast<int8_t*>(dst)); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        att.ConvertValue<uint16_t>(avi, ncomp, reinterpret_cast<uint16_t*>(dst));
        break;
      case TINYGLTF_COMPONENT_TYPE_SHORT: att.ConvertValue<int16_t>(avi, ncomp, reinterpret_cast<int16_t*>(dst)); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        att.ConvertValue<uint32_t>(avi, ncomp, reinterpret_cast<uint32_t*>(dst));
        break;
      default: return InvalidArgument("unsupported accessor component type");
    }
  }
  return Status::Ok();
}

Status DecodeDracoPrimitive(const tinygltf::Model& in, tinygltf::Model* out, int mi, int pi, PendingData* pending) {
  tinygltf::Primitive& prim = out->meshes[mi].primitives[pi];
  const std::string name = PrimName(mi, pi);
  const tinygltf::Value& ext = prim.extensions.at(kDracoExtensionName);
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ViewBytes(in, ExtensionBufferView(ext)));
  draco::DecoderBuffer buf;
  buf.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buf);
  if (!decoded.ok()) return InvalidArgument(name + ": Draco stream does not decode: " + decoded.status().error_msg_string());
  const draco::Mesh& dm = *decoded.value();
  if (!ext.Has("attributes") || !ext.Get("attributes").IsObject()) return InvalidArgument(name + ": Draco extension without attributes");
  const tinygltf::Value& atts = ext.Get("attributes");
  for (const std::string& semantic : atts.Keys()) {
    if (!prim.attributes.count(semantic)) return InvalidArgument(name + ": Draco attribute " + semantic + " is not in the primitive");
    const int acc = prim.attributes.at(semantic);
    if (acc < 0 || size_t(acc) >= out->accessors.size()) return InvalidArgument(name + ": bad accessor for " + semantic);
    const draco::PointAttribute* att = dm.GetAttributeByUniqueId(uint32_t(atts.Get(semantic).GetNumberAsInt()));
    if (att == nullptr) return InvalidArgument(name + ": Draco stream has no attribute for " + semantic);
    PendingData::AccessorData data;
    data.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    SM_RETURN_IF_ERROR(CopyDracoAttribute(dm, *att, out->accessors[acc], &data.bytes));
    tinygltf::Accessor& a = out->accessors[acc];
    a.count = dm.num_points();
    a.bufferView = -1;
    a.byteOffset = 0;
    a.sparse.isSparse = false;
    if (!a.minValues.empty() || semantic == "POSITION") {
      ComputeMinMaxBytes(data.bytes, a.componentType, ComponentCount(a.type), a.normalized, &a.minValues, &a.maxValues);
    }
    pending->accessors[acc] = std::move(data);
  }
  if (prim.indices < 0 || size_t(prim.indices) >= out->accessors.size()) return InvalidArgument(name + ": Draco primitive without indices");
  std::vector<uint32_t> indices(size_t(dm.num_faces()) * 3);
  for (draco::FaceIndex f(0); f < dm.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) indices[3 * f.value() + k] = dm.face(f)[k].value();
  }
  tinygltf::Accessor& ia = out->accessors[prim.indices];
  ia.componentType = IndexType(dm.num_points());
  ia.count = indices.size();
  ia.bufferView = -1;
  ia.byteOffset = 0;
  ia.sparse.isSparse = false;
  pending->accessors[prim.indices] = {IndexBytes(indices, ia.componentType), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER};
  prim.extensions.erase(kDracoExtensionName);
  return Status::Ok();
}

// Decodes our extension and Draco's into plain accessors.
Result<tinygltf::Model> DecodeAll(const tinygltf::Model& original, TranscodeReport* report, int layers,
                                  size_t prefix_bytes) {
  tinygltf::Model plain_in;
  int meshopt_views = 0;
  // EXT_meshopt_compression views are decoded; KHR_meshopt_compression
  // ones (a later codec) are refused by DecodeMeshoptViews.
  const auto uses = [&](const char* name) {
    return std::find(original.extensionsUsed.begin(), original.extensionsUsed.end(), name) !=
               original.extensionsUsed.end() ||
           std::any_of(original.bufferViews.begin(), original.bufferViews.end(),
                       [&](const tinygltf::BufferView& v) { return v.extensions.count(name) > 0; });
  };
  const bool meshopt = uses(kMeshoptExtensionName) || uses("KHR_meshopt_compression");
  if (meshopt) {
    plain_in = original;
    SM_RETURN_IF_ERROR(DecodeMeshoptViews(&plain_in, &meshopt_views));
    report->meshopt_views_decoded = meshopt_views;
    report->notes.push_back(std::to_string(meshopt_views) + " " + kMeshoptExtensionName + " bufferViews were decoded");
  }
  const tinygltf::Model& in = meshopt ? plain_in : original;
  tinygltf::Model out = in;
  PendingData pending;
  bool any = meshopt_views > 0;
  for (size_t mi = 0; mi < out.meshes.size(); ++mi) {
    for (size_t pi = 0; pi < out.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = out.meshes[mi].primitives[pi];
      if (prim.extensions.count(kExtensionName)) {
        PrimitiveReport rep;
        SM_RETURN_IF_ERROR(
            DecodeOurPrimitive(in, &out, int(mi), int(pi), layers, prefix_bytes, &pending, &rep, &report->notes));
        rep.compressed = false;
        report->primitives.push_back(rep);
        any = true;
      } else if (prim.extensions.count(kDracoExtensionName)) {
        SM_RETURN_IF_ERROR(DecodeDracoPrimitive(in, &out, int(mi), int(pi), &pending));
        report->notes.push_back(PrimName(int(mi), int(pi)) + ": KHR_draco_mesh_compression was decoded");
        any = true;
      }
    }
  }
  if (!any) return out;
  for (const char* ext : {kExtensionName, kDracoExtensionName}) {
    if (!AnyPrimitiveUses(out, ext)) {
      RemoveExtensionName(&out.extensionsUsed, ext);
      RemoveExtensionName(&out.extensionsRequired, ext);
    }
  }
  SM_RETURN_IF_ERROR(Finalize(in, &out, std::move(pending), &report->notes));
  return out;
}

// ------------------------------------------------------------------ encoding

// How many places reference each accessor.
std::vector<int> AccessorUses(const tinygltf::Model& m) {
  std::vector<int> uses(m.accessors.size(), 0);
  auto use = [&](int a) {
    if (a >= 0 && size_t(a) < uses.size()) ++uses[a];
  };
  for (const auto& mesh : m.meshes) {
    for (const auto& p : mesh.primitives) {
      for (const auto& [k, a] : p.attributes) use(a);
      use(p.indices);
      for (const auto& t : p.targets) {
        for (const auto& [k, a] : t) use(a);
      }
    }
  }
  for (const auto& s : m.skins) use(s.inverseBindMatrices);
  for (const auto& an : m.animations) {
    for (const auto& s : an.samplers) {
      use(s.input);
      use(s.output);
    }
  }
  return uses;
}

// Triangle list indices from a primitive of mode 4, 5 or 6.
Result<std::vector<uint32_t>> TriangleList(const tinygltf::Model& m, const tinygltf::Primitive& p, uint32_t num_vertices,
                                           std::string* note) {
  std::vector<uint32_t> idx;
  if (p.indices >= 0) {
    SM_ASSIGN_OR_RETURN(idx, ReadIndices(m, p.indices));
  } else {
    idx.resize(num_vertices);
    for (uint32_t i = 0; i < num_vertices; ++i) idx[i] = i;
    *note = "had no indices; they were generated";
  }
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    std::vector<uint32_t> tri;
    for (size_t i = 2; i < idx.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_FAN) tri.insert(tri.end(), {idx[0], idx[i - 1], idx[i]});
      else if (i % 2 == 0) tri.insert(tri.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else tri.insert(tri.end(), {idx[i - 1], idx[i - 2], idx[i]});
    }
    idx.swap(tri);
    *note += std::string(note->empty() ? "" : "; ") +
             (mode == TINYGLTF_MODE_TRIANGLE_FAN ? "triangle fan" : "triangle strip") + " converted to a triangle list";
  }
  if (idx.size() % 3 != 0) return InvalidArgument("index count is not a multiple of 3");
  for (uint32_t i : idx) {
    if (i >= num_vertices) return InvalidArgument("index " + std::to_string(i) + " out of range");
  }
  return idx;
}

// How far decoded values are from the input's (PrimitiveReport::AttributeError).
PrimitiveReport::AttributeError AttributeErrorOf(const MeshAttribute& in, const MeshAttribute& out) {
  PrimitiveReport::AttributeError e;
  const size_t c = size_t(in.components);
  const size_t n = c > 0 ? in.values.size() / c : 0;
  if (n == 0 || out.values.size() != in.values.size()) return e;
  e.angle = (in.kind == AttributeKind::kNormal || in.kind == AttributeKind::kTangent) && c >= 3;
  double scale = 1;
  if (in.kind == AttributeKind::kTexcoord) {
    double range = 0;
    for (size_t j = 0; j < c; ++j) {
      double lo = in.values[j], hi = lo;
      for (size_t v = 0; v < n; ++v) {
        lo = std::min(lo, in.values[v * c + j]);
        hi = std::max(hi, in.values[v * c + j]);
      }
      range = std::max(range, hi - lo);
    }
    if (range > 0) scale = 1 / range;
  }
  double sum = 0;
  for (size_t v = 0; v < n; ++v) {
    const double* a = &in.values[v * c];
    const double* b = &out.values[v * c];
    double d = 0;
    if (e.angle) {
      double dot = 0, la = 0, lb = 0;
      for (int j = 0; j < 3; ++j) {
        dot += a[j] * b[j];
        la += a[j] * a[j];
        lb += b[j] * b[j];
      }
      if (la > 0 && lb > 0) d = std::acos(std::clamp(dot / std::sqrt(la * lb), -1.0, 1.0)) * 180 / 3.14159265358979323846;
    } else {
      for (size_t j = 0; j < c; ++j) d = std::max(d, std::abs(a[j] - b[j]) * scale);
    }
    e.max = std::max(e.max, d);
    sum += d;
  }
  e.mean = sum / double(n);
  return e;
}

// Width and height from a PNG's IHDR or a JPEG's start-of-frame segment;
// false for other formats or damaged headers.
bool ImageSize(const unsigned char* b, size_t n, int* w, int* h) {
  auto be16 = [&](size_t i) { return (int(b[i]) << 8) | int(b[i + 1]); };
  auto be32 = [&](size_t i) { return (uint32_t(be16(i)) << 16) | uint32_t(be16(i + 2)); };
  if (n >= 24 && std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0 && std::memcmp(b + 12, "IHDR", 4) == 0) {
    const uint32_t pw = be32(16), ph = be32(20);
    if (pw == 0 || ph == 0 || pw > (1u << 20) || ph > (1u << 20)) return false;
    *w = int(pw);
    *h = int(ph);
    return true;
  }
  if (n >= 4 && b[0] == 0xFF && b[1] == 0xD8) {
    size_t i = 2;
    while (i + 9 < n) {
      if (b[i] != 0xFF) return false;
      const int marker = b[i + 1];
      if (marker == 0xFF) {
        ++i;
        continue;
      }
      const size_t len = size_t(be16(i + 2));
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) {
        *h = be16(i + 5);
        *w = be16(i + 7);
        return *w > 0 && *h > 0;
      }
      if (len < 2) return false;
      i += 2 + len;
    }
  }
  return false;
}

// The largest texture a primitive's material reads with TEXCOORD_`set`.
void TextureSizeForSet(const tinygltf::Model& m, const tinygltf::Primitive& p, int set, int* w, int* h) {
  *w = *h = 0;
  if (p.material < 0 || size_t(p.material) >= m.materials.size()) return;
  const tinygltf::Material& mat = m.materials[p.material];
  const std::pair<int, int> refs[] = {{mat.pbrMetallicRoughness.baseColorTexture.index, mat.pbrMetallicRoughness.baseColorTexture.texCoord},
                                      {mat.pbrMetallicRoughness.metallicRoughnessTexture.index, mat.pbrMetallicRoughness.metallicRoughnessTexture.texCoord},
                                      {mat.normalTexture.index, mat.normalTexture.texCoord},
                                      {mat.occlusionTexture.index, mat.occlusionTexture.texCoord},
                                      {mat.emissiveTexture.index, mat.emissiveTexture.texCoord}};
  for (const auto& [tex, coord] : refs) {
    if (coord != set || tex < 0 || size_t(tex) >= m.textures.size()) continue;
    const int src = m.textures[tex].source;
    if (src < 0 || size_t(src) >= m.images.size()) continue;
    const tinygltf::Image& img = m.images[src];
    const unsigned char* bytes = img.image.data();
    size_t n = img.image.size();
    if (n == 0 && img.bufferView >= 0 && size_t(img.bufferView) < m.bufferViews.size()) {
      const tinygltf::BufferView& v = m.bufferViews[img.bufferView];
      if (v.buffer >= 0 && size_t(v.buffer) < m.buffers.size() && v.byteOffset <= m.buffers[v.buffer].data.size() &&
          v.byteLength <= m.buffers[v.buffer].data.size() - v.byteOffset) {
        bytes = m.buffers[v.buffer].data.data() + v.byteOffset;
        n = v.byteLength;
      }
    }
    int iw = 0, ih = 0;
    if (n > 0 && ImageSize(bytes, n, &iw, &ih) && int64_t(iw) * ih > int64_t(*w) * *h) {
      *w = iw;
      *h = ih;
    }
  }
}

// UV error in texels of a w x h texture.
void TexelError(const MeshAttribute& in, const MeshAttribute& out, int w, int h, PrimitiveReport::AttributeError* e) {
  e->texture_width = w;
  e->texture_height = h;
  const size_t c = size_t(in.components);
  if (c < 2 || w <= 0 || h <= 0 || out.values.size() != in.values.size()) return;
  const size_t n = in.values.size() / c;
  double sum = 0;
  for (size_t v = 0; v < n; ++v) {
    const double d = std::max(std::abs(in.values[v * c] - out.values[v * c]) * w,
                              std::abs(in.values[v * c + 1] - out.values[v * c + 1]) * h);
    e->texel_max = std::max(e->texel_max, d);
    sum += d;
  }
  e->texel_mean = n > 0 ? sum / double(n) : 0;
}

// Dense element bytes reordered: element i of the result is element order[i].
std::vector<uint8_t> Permute(const std::vector<uint8_t>& bytes, size_t elem, const std::vector<uint32_t>& order) {
  std::vector<uint8_t> out(order.size() * elem);
  for (size_t i = 0; i < order.size(); ++i) std::memcpy(&out[i * elem], &bytes[order[i] * elem], elem);
  return out;
}

// Rewrites an attribute accessor of a compressed primitive in decoded order;
// returns the accessor index the primitive should use.
Result<int> RewriteAttribute(const tinygltf::Model& in, tinygltf::Model* out, int acc, bool shared,
                             const std::vector<uint32_t>& order, PendingData* pending) {
  SM_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadAccessorBytes(in, acc));
  const tinygltf::Accessor& src = in.accessors[acc];
  const size_t elem = size_t(ComponentSize(src.componentType) * ComponentCount(src.type));
  std::vector<uint8_t> permuted = Permute(bytes, elem, order);
  int target = acc;
  if (shared) {
    target = int(out->accessors.size());
    out->accessors.push_back(src);
  }
  tinygltf::Accessor& a = out->accessors[target];
  a.count = order.size();
  a.bufferView = -1;
  a.byteOffset = 0;
  a.sparse.isSparse = false;
  if (!a.minValues.empty() || !a.maxValues.empty()) {
    ComputeMinMaxBytes(permuted, a.componentType, ComponentCount(a.type), a.normalized, &a.minValues, &a.maxValues);
  }
  pending->accessors[target] = {std::move(permuted), TINYGLTF_TARGET_ARRAY_BUFFER};
  return target;
}

std::array<uint32_t, 3> Rotated(uint32_t a, uint32_t b, uint32_t c) {
  if (b < a && b <= c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

Status EncodePrimitive(const tinygltf::Model& in, tinygltf::Model* out, int mi, int pi,
                       const ModelEncodeOptions& model_options, const std::vector<int>& uses, PendingData* pending,
                       PrimitiveReport* rep) {
  const EncodeOptions& options = model_options.codec;
  tinygltf::Primitive& prim = out->meshes[mi].primitives[pi];
  rep->mesh = mi;
  rep->primitive = pi;
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  // Points without indices are coded as a stream of vertices without faces
  // (mode tg); with indices they stay as they are.
  const bool points = mode == TINYGLTF_MODE_POINTS;
  if (points && prim.indices >= 0) {
    rep->note = "left uncompressed: points with indices";
    return Status::Ok();
  }
  if (!points && mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    static const char* kModes[] = {"points", "lines", "line loop", "line strip"};
    rep->note = std::string("left uncompressed: ") + (mode >= 0 && mode < 4 ? kModes[mode] : "unknown mode") +
                " (the extension codes triangles)";
    return Status::Ok();
  }
  if (!prim.attributes.count("POSITION")) {
    rep->note = "left uncompressed: no POSITION attribute";
    return Status::Ok();
  }
  const int pos_acc = prim.attributes.at("POSITION");
  if (pos_acc < 0 || size_t(pos_acc) >= in.accessors.size() || in.accessors[pos_acc].type != TINYGLTF_TYPE_VEC3) {
    rep->note = "left uncompressed: POSITION is not a VEC3 accessor";
    return Status::Ok();
  }
  Result<std::vector<float>> positions = ReadAccessorFloats(in, pos_acc);
  if (!positions.ok()) {
    rep->note = "left uncompressed: " + positions.status().message();
    return Status::Ok();
  }
  const uint32_t num_vertices = uint32_t(in.accessors[pos_acc].count);
  std::string conversion;
  Result<std::vector<uint32_t>> tri =
      points ? Result<std::vector<uint32_t>>(std::vector<uint32_t>()) : TriangleList(in, prim, num_vertices, &conversion);
  if (!tri.ok()) {
    rep->note = "left uncompressed: " + tri.status().message();
    return Status::Ok();
  }

  // Accessors shared with other primitives cannot be reordered for this one:
  // the primitive then gets its own copies, holding only the vertices it uses.
  bool shared = false;
  auto check = [&](int a) { shared |= a >= 0 && size_t(a) < uses.size() && uses[a] > 1; };
  for (const auto& [k, a] : prim.attributes) check(a);
  for (const auto& t : prim.targets) {
    for (const auto& [k, a] : t) check(a);
  }
  const bool indices_shared = prim.indices >= 0 && uses[prim.indices] > 1;
  std::vector<uint32_t> vertex_set;  // codec vertex -> accessor vertex
  Mesh mesh;
  bool compact = shared && !points;
  if (!model_options.keep_unused && !points) {
    std::vector<uint8_t> used(num_vertices, 0);
    for (uint32_t i : *tri) used[i] = 1;
    compact |= std::find(used.begin(), used.end(), 0) != used.end();
  }
  if (compact) {
    std::vector<uint32_t> local(num_vertices, 0xFFFFFFFFu);
    std::vector<uint8_t> used(num_vertices, 0);
    for (uint32_t i : *tri) used[i] = 1;
    for (uint32_t v = 0; v < num_vertices; ++v) {
      if (!used[v]) continue;
      local[v] = uint32_t(vertex_set.size());
      vertex_set.push_back(v);
    }
    for (uint32_t i : *tri) mesh.indices.push_back(local[i]);
    const size_t unused = num_vertices - vertex_set.size();
    if (unused > 0) {
      conversion += std::string(conversion.empty() ? "" : "; ") + std::to_string(unused) +
                    (shared ? " vertices of its shared accessors that it does not use are not stored with it"
                            : " vertices that no triangle uses were removed (--keep-unused keeps them)");
    }
  } else {
    vertex_set.resize(num_vertices);
    for (uint32_t v = 0; v < num_vertices; ++v) vertex_set[v] = v;
    mesh.indices = std::move(*tri);
  }
  mesh.positions.resize(vertex_set.size() * 3);
  for (size_t i = 0; i < vertex_set.size(); ++i) {
    for (int k = 0; k < 3; ++k) mesh.positions[3 * i + k] = (*positions)[3 * vertex_set[i] + k];
  }

  const auto t0 = Clock::now();
  EncodeOptions point_options = options;
  GeometryGoal point_goal = model_options.goal;
  if (points) {
    // No faces, no patches: mode tg, without bspline's layers and refinement.
    point_options.mode = GeometryMode::kTg;
    point_options.layer_bpv.clear();
    point_goal.auto_mode = false;
    point_goal.refine_qp = 0;
    point_goal.refine_sparse = 0;
    point_goal.layer_errors.clear();
  }
  Result<ChosenGeometry> chosen = ChooseAndEncode(mesh, points ? point_options : options,
                                                  points ? point_goal : model_options.goal);
  const auto t1 = Clock::now();
  if (!chosen.ok()) {
    const EncodeOptions& used = points ? point_options : options;
    const bool goal = TargetBytes(used, mesh.num_vertices()) > 0 || model_options.goal.max_error > 0 ||
                      model_options.goal.near_lossless_qp > 0 || !used.layer_bpv.empty() ||
                      (!points && !model_options.goal.layer_errors.empty());
    if (goal && chosen.status().code() == StatusCode::kInvalidArgument) {
      return InvalidArgument(PrimName(mi, pi) + " (" + std::to_string(mesh.num_vertices()) +
                             " vertices): cannot meet the target: " + chosen.status().message());
    }
    rep->note = "left uncompressed: " + chosen.status().ToString();
    return Status::Ok();
  }
  EncodedMesh* enc = &chosen->encoded;
  const Mesh* dec = &chosen->decoded;
  // Self-check: the decoded triangles are the input's, face by face.
  if (dec->num_faces() != mesh.num_faces() || dec->num_vertices() != mesh.num_vertices()) {
    return Internal(PrimName(mi, pi) + ": decoded counts differ from the input");
  }
  for (uint32_t j = 0; j < dec->num_faces(); ++j) {
    const uint32_t f = enc->face_map[j];
    const uint32_t* d = &dec->indices[3 * j];
    if (Rotated(enc->vertex_map[d[0]], enc->vertex_map[d[1]], enc->vertex_map[d[2]]) !=
        Rotated(mesh.indices[3 * f], mesh.indices[3 * f + 1], mesh.indices[3 * f + 2])) {
      return Internal(PrimName(mi, pi) + ": decoded face " + std::to_string(j) + " differs from the input");
    }
  }

  // Decoded vertex i is accessor vertex order[i].
  std::vector<uint32_t> order(enc->vertex_map.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = vertex_set[enc->vertex_map[i]];

  // Every attribute the stream can carry goes into its attributes section;
  // the rest stay accessors in decoded order.
  int dense = 0;
  std::vector<MeshAttribute> stream_attributes;
  std::vector<std::string> stream_semantics, raw_semantics, raw_reasons;
  // TANGENT last: its prediction uses the texture coordinates before it.
  std::vector<std::pair<std::string, int>> semantics;
  for (const auto& [semantic, acc] : prim.attributes) {
    if (semantic != "POSITION" && semantic != "TANGENT") semantics.emplace_back(semantic, acc);
  }
  if (prim.attributes.count("TANGENT")) semantics.emplace_back("TANGENT", prim.attributes.at("TANGENT"));
  for (const auto& [semantic, acc] : semantics) {
    MeshAttribute a;
    std::string why = "--raw-attributes";
    if (!model_options.raw_attributes &&
        ToStreamAttribute(in, acc, semantic, model_options.attribute_bits, order, &a, &why)) {
      stream_attributes.push_back(std::move(a));
      stream_semantics.push_back(semantic);
      continue;
    }
    if (!model_options.raw_attributes) raw_reasons.push_back(why);
    raw_semantics.push_back(semantic);
  }
  // Morph targets: their deltas are generic attributes of the stream too.
  struct TargetAttribute {
    size_t target;
    std::string semantic;
  };
  std::vector<TargetAttribute> stream_targets;  // after the primitive's attributes, in stream order
  std::vector<std::pair<size_t, std::string>> raw_targets;
  for (size_t t = 0; t < prim.targets.size(); ++t) {
    for (const auto& [semantic, acc] : prim.targets[t]) {
      MeshAttribute a;
      std::string why = "--raw-attributes";
      if (!model_options.raw_attributes &&
          ToStreamAttribute(in, acc, "_TARGET", model_options.attribute_bits, order, &a, &why)) {
        a.kind = AttributeKind::kGeneric;
        stream_attributes.push_back(std::move(a));
        stream_targets.push_back({t, semantic});
        continue;
      }
      if (!model_options.raw_attributes) raw_reasons.push_back("target " + std::to_string(t) + " " + why);
      raw_targets.emplace_back(t, semantic);
    }
  }
  std::vector<MeshAttribute> decoded_attributes;
  if (!stream_attributes.empty()) {
    const Status st = AttachAttributes(*dec, stream_attributes, enc, &decoded_attributes, options.attribute_predictors);
    if (!st.ok()) return Status(st.code(), PrimName(mi, pi) + ": " + st.message());
  }
  // Never larger than what it replaces: the input's POSITION, indices and
  // the accessors of the attributes the stream carries.
  size_t replaced = size_t(in.accessors[pos_acc].count) * 12;
  if (prim.indices >= 0) {
    const tinygltf::Accessor& ia = in.accessors[prim.indices];
    replaced += size_t(ia.count) * size_t(std::max(1, ComponentSize(ia.componentType)));
  }
  for (const std::string& semantic : stream_semantics) {
    const tinygltf::Accessor& a = in.accessors[prim.attributes.at(semantic)];
    replaced += size_t(a.count) * size_t(ComponentSize(a.componentType) * ComponentCount(a.type));
  }
  for (const TargetAttribute& ta : stream_targets) {
    const tinygltf::Accessor& a = in.accessors[prim.targets[ta.target].at(ta.semantic)];
    replaced += size_t(a.count) * size_t(ComponentSize(a.componentType) * ComponentCount(a.type));
  }
  if (enc->bytes.size() >= replaced) {
    rep->note = "left uncompressed: its stream (" + std::to_string(enc->bytes.size()) +
                " bytes) is not smaller than the accessors it would replace (" + std::to_string(replaced) + " bytes)";
    return Status::Ok();
  }
  for (const std::string& semantic : raw_semantics) {
    int& acc = prim.attributes[semantic];
    dense += in.accessors[acc].sparse.isSparse;
    SM_ASSIGN_OR_RETURN(acc, RewriteAttribute(in, out, acc, shared, order, pending));
  }
  // The accessors of stream attributes: no data, the decoded count and
  // bounds. Stream attribute k is a primitive attribute for k below the
  // number of semantics, then a target's.
  for (size_t k = 0; k < stream_attributes.size(); ++k) {
    const bool of_target = k >= stream_semantics.size();
    const TargetAttribute* ta = of_target ? &stream_targets[k - stream_semantics.size()] : nullptr;
    int& acc = of_target ? prim.targets[ta->target][ta->semantic] : prim.attributes[stream_semantics[k]];
    const tinygltf::Accessor src = in.accessors[acc];
    if (shared) {
      acc = int(out->accessors.size());
      out->accessors.push_back(src);
    }
    tinygltf::Accessor& a = out->accessors[acc];
    a.bufferView = -1;
    a.byteOffset = 0;
    a.sparse.isSparse = false;
    a.count = order.size();
    if (!a.minValues.empty() || !a.maxValues.empty()) {
      ComputeMinMaxBytes(ValuesToBytes(decoded_attributes[k].values, decoded_attributes[k].type), a.componentType,
                         ComponentCount(a.type), a.normalized, &a.minValues, &a.maxValues);
    }
    rep->attributes.emplace_back(of_target ? "targets/" + std::to_string(ta->target) + "/" + ta->semantic
                                           : stream_semantics[k],
                                 enc->stats.attributes[k]);
    rep->attribute_errors.push_back(AttributeErrorOf(stream_attributes[k], decoded_attributes[k]));
    if (!of_target && stream_attributes[k].kind == AttributeKind::kTexcoord &&
        stream_semantics[k].rfind("TEXCOORD_", 0) == 0) {
      int w = 0, h = 0;
      TextureSizeForSet(in, in.meshes[mi].primitives[pi], std::atoi(stream_semantics[k].c_str() + 9), &w, &h);
      if (w > 0) TexelError(stream_attributes[k], decoded_attributes[k], w, h, &rep->attribute_errors.back());
    }
  }
  if (!raw_reasons.empty()) {
    std::string list;
    for (const std::string& r : raw_reasons) list += (list.empty() ? "" : ", ") + r;
    conversion += std::string(conversion.empty() ? "" : "; ") + "kept as accessors: " + list;
  }
  for (const auto& [t, semantic] : raw_targets) {
    int& acc = prim.targets[t][semantic];
    dense += in.accessors[acc].sparse.isSparse;
    SM_ASSIGN_OR_RETURN(acc, RewriteAttribute(in, out, acc, shared, order, pending));
  }
  if (dense > 0) {
    conversion += std::string(conversion.empty() ? "" : "; ") + std::to_string(dense) +
                  " sparse accessors were written dense, in decoded vertex order";
  }
  int pos_out = pos_acc;
  if (shared) {
    pos_out = int(out->accessors.size());
    out->accessors.push_back(in.accessors[pos_acc]);
    prim.attributes["POSITION"] = pos_out;
  }
  SetPositionAccessor(&out->accessors[pos_out], dec->positions);
  out->accessors[pos_out].name = in.accessors[pos_acc].name;

  int idx_out = prim.indices;
  if (points) {
    prim.mode = TINYGLTF_MODE_POINTS;
    idx_out = -1;
  } else if (idx_out < 0 || indices_shared) {
    idx_out = int(out->accessors.size());
    out->accessors.emplace_back();
    prim.indices = idx_out;
  }
  if (!points) {
    tinygltf::Accessor& ia = out->accessors[idx_out];
    ia.bufferView = -1;
    ia.byteOffset = 0;
    ia.type = TINYGLTF_TYPE_SCALAR;
    ia.componentType = IndexType(dec->num_vertices());
    ia.normalized = false;
    ia.count = dec->indices.size();
    ia.sparse.isSparse = false;
    ia.minValues.clear();
    ia.maxValues.clear();
    prim.mode = TINYGLTF_MODE_TRIANGLES;
  }

  tinygltf::Value::Object ext;
  tinygltf::Value::Object atts;
  atts["POSITION"] = tinygltf::Value(0);
  for (size_t k = 0; k < stream_semantics.size(); ++k) atts[stream_semantics[k]] = tinygltf::Value(int(k + 1));
  if (!stream_targets.empty()) {
    // "targets": for each morph target, its semantics' stream ids.
    std::vector<tinygltf::Value::Object> targets(prim.targets.size());
    for (size_t k = 0; k < stream_targets.size(); ++k) {
      targets[stream_targets[k].target][stream_targets[k].semantic] =
          tinygltf::Value(int(stream_semantics.size() + k + 1));
    }
    tinygltf::Value::Array list;
    for (auto& t : targets) list.push_back(tinygltf::Value(t));
    ext["targets"] = tinygltf::Value(list);
  }
  ext["attributes"] = tinygltf::Value(atts);
  const GeometryMode mode_used = chosen->options.mode;
  ext["mode"] = tinygltf::Value(std::string(GeometryModeName(mode_used)));
  if (mode_used == GeometryMode::kBspline) {
    // Where each quality layer ends in the bufferView: a loader may fetch a
    // prefix and decode the layers it holds.
    // (None when every component was small enough for mode tg.)
    tinygltf::Value::Array layers;
    for (size_t end : enc->layer_prefix) layers.push_back(tinygltf::Value(int(end)));
    if (!layers.empty()) ext["layers"] = tinygltf::Value(layers);
    const double diag = ScaleOf(mesh).diagonal;
    for (size_t k = 0; k < enc->layer_positions.size(); ++k) {
      const std::vector<float>& pos = enc->layer_positions[k];
      rep->layer_prefix.push_back(enc->layer_prefix[k]);
      rep->layer_max_error.push_back(diag > 0 ? MaxVertexError(mesh, pos, enc->vertex_map) / diag : 0.0);
      rep->layer_rms_error.push_back(diag > 0 ? RmsVertexError(mesh, pos, enc->vertex_map) / diag : 0.0);
    }
  }
  prim.extensions[kExtensionName] = tinygltf::Value(ext);
  pending->streams.push_back({mi, pi, kExtensionName, enc->bytes, {}});

  rep->compressed = true;
  rep->note = conversion;
  if (!chosen->warning.empty()) rep->note += (rep->note.empty() ? "" : "; ") + chosen->warning;
  rep->vertices = dec->num_vertices();
  rep->faces = dec->num_faces();
  rep->stream_bytes = enc->bytes.size();
  rep->raw_bytes = size_t(dec->num_vertices()) * 12 + size_t(dec->num_faces()) * 12;
  for (const MeshAttribute& a : stream_attributes) {
    rep->raw_bytes += a.values.size() * size_t(ComponentSize(GltfComponentType(a.type)));
  }
  rep->encode_ms = chosen->encode_ms;
  rep->decode_ms = chosen->decode_ms;
  rep->choose_ms = Ms(t0, t1);
  rep->mode = mode_used;
  rep->position_bits = chosen->options.position_bits;
  rep->choice = chosen->reason;
  rep->distortion = chosen->distortion;
  rep->stats = enc->stats;
  rep->vertex_order = std::move(order);
  rep->face_map = enc->face_map;
  return Status::Ok();
}

// The first extension the model uses that might refer to accessors (one
// splinemesh does not know to refer to none), or "".
std::string UnknownAccessorExtension(const tinygltf::Model& m) {
  static const std::set<std::string> kSafe = {
      kExtensionName, "KHR_mesh_quantization", "KHR_texture_transform", "KHR_lights_punctual",
      "KHR_materials_emissive_strength", "KHR_materials_clearcoat", "KHR_materials_ior", "KHR_materials_sheen",
      "KHR_materials_specular", "KHR_materials_transmission", "KHR_materials_unlit", "KHR_materials_volume",
      "KHR_materials_iridescence", "KHR_materials_anisotropy", "KHR_materials_variants", "KHR_texture_basisu",
      "EXT_texture_webp", "KHR_materials_pbrSpecularGlossiness", "KHR_materials_dispersion"};
  for (const std::string& e : m.extensionsUsed) {
    if (!kSafe.count(e)) return e;
  }
  return "";
}

// Removes accessors nothing references and renumbers the references, when
// the model holds no extension that could reference accessors unknown to us.
void PruneAccessors(tinygltf::Model* m, PendingData* pending, TranscodeReport* report) {
  const std::string unknown = UnknownAccessorExtension(*m);
  if (!unknown.empty()) {
    report->notes.push_back("unused accessors were kept because the model uses " + unknown);
    return;
  }
  std::vector<int> uses = AccessorUses(*m);
  std::vector<int> remap(m->accessors.size(), -1);
  std::vector<tinygltf::Accessor> kept;
  for (size_t i = 0; i < m->accessors.size(); ++i) {
    if (uses[i] == 0) continue;
    remap[i] = int(kept.size());
    kept.push_back(std::move(m->accessors[i]));
  }
  m->accessors = std::move(kept);
  std::map<int, PendingData::AccessorData> moved;
  for (auto& [a, data] : pending->accessors) {
    if (remap[a] >= 0) moved[remap[a]] = std::move(data);
  }
  pending->accessors = std::move(moved);
  auto fix = [&](int& a) {
    if (a >= 0 && size_t(a) < remap.size()) a = remap[a];
  };
  for (auto& mesh : m->meshes) {
    for (auto& p : mesh.primitives) {
      for (auto& [k, a] : p.attributes) fix(a);
      fix(p.indices);
      for (auto& t : p.targets) {
        for (auto& [k, a] : t) fix(a);
      }
    }
  }
  for (auto& s : m->skins) fix(s.inverseBindMatrices);
  for (auto& an : m->animations) {
    for (auto& s : an.samplers) {
      fix(s.input);
      fix(s.output);
    }
  }
}

// Recomputes min / max of every accessor that declares them and has data,
// so that bounds written imprecisely by another tool become exact.
void RefreshBounds(tinygltf::Model* m, TranscodeReport* report) {
  int fixed = 0;
  for (size_t i = 0; i < m->accessors.size(); ++i) {
    tinygltf::Accessor& a = m->accessors[i];
    if (a.minValues.empty() && a.maxValues.empty()) continue;
    if (a.bufferView < 0 && !a.sparse.isSparse) continue;
    Result<std::vector<uint8_t>> bytes = ReadAccessorBytes(*m, int(i));
    if (!bytes.ok() || a.count == 0) continue;
    std::vector<double> mn, mx;
    ComputeMinMaxBytes(*bytes, a.componentType, ComponentCount(a.type), a.normalized, &mn, &mx);
    if (mn != a.minValues || mx != a.maxValues) {
      ++fixed;
      a.minValues = std::move(mn);
      a.maxValues = std::move(mx);
    }
  }
  if (fixed > 0) report->notes.push_back("corrected the min / max bounds of " + std::to_string(fixed) + " accessors");
}

}  // namespace

Result<tinygltf::Model> DecodeModel(const tinygltf::Model& in, TranscodeReport* report, int layers,
                                    size_t prefix_bytes) {
  SM_ASSIGN_OR_RETURN(tinygltf::Model out, DecodeAll(in, report, layers, prefix_bytes));
  RefreshBounds(&out, report);
  return out;
}

Result<tinygltf::Model> EncodeModel(const tinygltf::Model& original, const ModelEncodeOptions& options,
                                    TranscodeReport* report) {
  // Plain data first: decode Draco, meshopt and our own extension.
  TranscodeReport decode_report;
  SM_ASSIGN_OR_RETURN(tinygltf::Model in, DecodeAll(original, &decode_report, 0, 0));
  report->notes.insert(report->notes.end(), decode_report.notes.begin(), decode_report.notes.end());
  if (!decode_report.primitives.empty()) {
    report->notes.push_back(std::to_string(decode_report.primitives.size()) +
                            " primitives already used EXT_bspline_mesh_compression; they were decoded and re-encoded");
  }

  tinygltf::Model out = in;
  PendingData pending;
  const std::vector<int> uses = AccessorUses(in);
  // Primitives with the same accessors (a geometry several meshes share)
  // are coded once: the later ones refer to the first one's stream and
  // accessors.
  std::map<std::string, std::pair<size_t, size_t>> coded;  // key -> (report index, stream index)
  for (size_t mi = 0; mi < in.meshes.size(); ++mi) {
    for (size_t pi = 0; pi < in.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& ip = in.meshes[mi].primitives[pi];
      std::string key = std::to_string(ip.mode) + "|" + std::to_string(ip.indices);
      for (const auto& [semantic, acc] : ip.attributes) key += "|" + semantic + "=" + std::to_string(acc);
      for (const auto& target : ip.targets) {
        key += "|target";
        for (const auto& [semantic, acc] : target) key += "|" + semantic + "=" + std::to_string(acc);
      }
      if (auto it = coded.find(key); it != coded.end()) {
        PrimitiveReport rep = report->primitives[it->second.first];
        PendingData::Stream& stream = pending.streams[it->second.second];
        const tinygltf::Primitive& first = out.meshes[stream.mesh].primitives[stream.primitive];
        tinygltf::Primitive& prim = out.meshes[mi].primitives[pi];
        prim.attributes = first.attributes;
        prim.indices = first.indices;
        prim.mode = first.mode;
        prim.targets = first.targets;
        prim.extensions[kExtensionName] = first.extensions.at(kExtensionName);
        stream.also.emplace_back(int(mi), int(pi));
        rep.mesh = int(mi);
        rep.primitive = int(pi);
        rep.shares_stream = true;
        rep.note = "the same accessors as mesh " + std::to_string(stream.mesh) + " primitive " +
                   std::to_string(stream.primitive) + ": refers to its stream";
        report->primitives.push_back(rep);
        continue;
      }
      PrimitiveReport rep;
      const size_t streams_before = pending.streams.size();
      if (options.progress) {
        const auto pos = ip.attributes.find("POSITION");
        const size_t nv = pos != ip.attributes.end() && pos->second >= 0 && size_t(pos->second) < in.accessors.size()
                              ? in.accessors[pos->second].count
                              : 0;
        options.progress("mesh " + std::to_string(mi + 1) + "/" + std::to_string(in.meshes.size()) + " primitive " +
                         std::to_string(pi) + " (" + std::to_string(nv) + " vertices)");
      }
      SM_RETURN_IF_ERROR(EncodePrimitive(in, &out, int(mi), int(pi), options, uses, &pending, &rep));
      if (rep.compressed && pending.streams.size() == streams_before + 1) {
        coded[key] = {report->primitives.size(), streams_before};
      }
      report->primitives.push_back(rep);
    }
  }
  if (AnyPrimitiveUses(out, kExtensionName)) {
    AddExtensionName(&out.extensionsUsed, kExtensionName);
    AddExtensionName(&out.extensionsRequired, kExtensionName);
  }
  PruneAccessors(&out, &pending, report);
  if (options.progress) options.progress("finishing");
  if (options.compress_animation) {
    const std::string unknown = UnknownAccessorExtension(out);
    if (unknown.empty()) {
      SM_RETURN_IF_ERROR(PlanAnimationCompression(&out, options.animation_bits, &pending, &report->animation));
    } else {
      report->animation.notes.push_back("--compress-animation did nothing: the model uses " + unknown +
                                        ", which may refer to accessors splinemesh does not know of");
    }
  }
  SM_RETURN_IF_ERROR(Finalize(in, &out, std::move(pending), &report->notes));
  RefreshBounds(&out, report);
  return out;
}

}  // namespace splinemesh
