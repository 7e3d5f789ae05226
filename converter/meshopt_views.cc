// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "meshopt_views.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <tuple>

namespace splinemesh {

namespace {

// Decoded bytes may be at most this many times the compressed bytes (plus a
// little): a bound on what a hostile `count` can make us allocate. The
// vertex codec stores at least 2 bits per 16 bytes of a byte plane, well
// under this ratio.
constexpr size_t kMaxExpansion = 1024;
constexpr size_t kMaxDecodedBytes = size_t(1) << 31;

bool GetInt(const tinygltf::Value& obj, const char* key, size_t* out, bool required) {
  if (!obj.Has(key)) return !required;
  const tinygltf::Value& v = obj.Get(key);
  if (!v.IsNumber() && !v.IsInt()) return false;
  const double d = v.GetNumberAsDouble();
  if (!(d >= 0) || d > 9.0e15 || d != std::floor(d)) return false;
  *out = size_t(d);
  return true;
}

std::string GetString(const tinygltf::Value& obj, const char* key, const std::string& fallback) {
  if (!obj.Has(key) || !obj.Get(key).IsString()) return fallback;
  return obj.Get(key).Get<std::string>();
}

// Decodes one view's compressed bytes; the checks keep every parameter
// inside what libmeshoptimizer asserts on.
Status DecodeView(const tinygltf::Model& m, int index, std::vector<uint8_t>* out) {
  const std::string name = "bufferView " + std::to_string(index) + " (" + kMeshoptExtensionName + ")";
  const tinygltf::Value& e = m.bufferViews[index].extensions.at(kMeshoptExtensionName);
  if (!e.IsObject()) return InvalidArgument(name + ": the extension is not an object");
  size_t buffer = 0, offset = 0, length = 0, stride = 0, count = 0;
  if (!GetInt(e, "buffer", &buffer, true) || !GetInt(e, "byteOffset", &offset, false) ||
      !GetInt(e, "byteLength", &length, true) || !GetInt(e, "byteStride", &stride, true) ||
      !GetInt(e, "count", &count, true)) {
    return InvalidArgument(name + ": buffer, byteLength, byteStride and count must be non-negative integers");
  }
  const std::string mode = GetString(e, "mode", "");
  const std::string filter = GetString(e, "filter", "NONE");
  if (buffer >= m.buffers.size()) return InvalidArgument(name + ": buffer " + std::to_string(buffer) + " does not exist");
  const std::vector<unsigned char>& data = m.buffers[buffer].data;
  if (offset > data.size() || length > data.size() - offset) {
    return InvalidArgument(name + ": bytes " + std::to_string(offset) + "+" + std::to_string(length) +
                           " are outside buffer " + std::to_string(buffer) + " (" + std::to_string(data.size()) +
                           " bytes)");
  }
  if (stride == 0 || stride > 256 || count > kMaxDecodedBytes / stride) {
    return InvalidArgument(name + ": byteStride " + std::to_string(stride) + " or count " + std::to_string(count) +
                           " out of range");
  }
  const size_t decoded = count * stride;
  if (decoded > kMaxExpansion * length + 4096) {
    return InvalidArgument(name + ": " + std::to_string(decoded) + " decoded bytes from " + std::to_string(length) +
                           " cannot be real data");
  }
  if (m.bufferViews[index].byteLength != decoded) {
    return InvalidArgument(name + ": the view's byteLength " + std::to_string(m.bufferViews[index].byteLength) +
                           " is not count x byteStride = " + std::to_string(decoded));
  }
  out->assign(decoded, 0);
  const unsigned char* src = data.data() + offset;
  int rc = -1;
  if (mode == "ATTRIBUTES") {
    if (stride % 4 != 0) return InvalidArgument(name + ": mode ATTRIBUTES needs a byteStride that is a multiple of 4");
    rc = meshopt_decodeVertexBuffer(out->data(), count, stride, src, length);
  } else if (mode == "TRIANGLES" || mode == "INDICES") {
    if (stride != 2 && stride != 4) return InvalidArgument(name + ": mode " + mode + " needs byteStride 2 or 4");
    if (filter != "NONE") return InvalidArgument(name + ": filter " + filter + " is only allowed with mode ATTRIBUTES");
    if (mode == "TRIANGLES") {
      if (count % 3 != 0) return InvalidArgument(name + ": mode TRIANGLES needs a count divisible by 3");
      rc = meshopt_decodeIndexBuffer(out->data(), count, stride, src, length);
    } else {
      rc = meshopt_decodeIndexSequence(out->data(), count, stride, src, length);
    }
  } else {
    return InvalidArgument(name + ": unknown mode '" + mode + "'");
  }
  if (rc != 0) return InvalidArgument(name + ": the compressed data is malformed");
  if (filter == "NONE") return Status::Ok();
  if (filter == "OCTAHEDRAL") {
    if (stride != 4 && stride != 8) return InvalidArgument(name + ": filter OCTAHEDRAL needs byteStride 4 or 8");
    meshopt_decodeFilterOct(out->data(), count, stride);
  } else if (filter == "QUATERNION") {
    if (stride != 8) return InvalidArgument(name + ": filter QUATERNION needs byteStride 8");
    meshopt_decodeFilterQuat(out->data(), count, stride);
  } else if (filter == "EXPONENTIAL") {
    meshopt_decodeFilterExp(out->data(), count, stride);
  } else {
    return InvalidArgument(name + ": unknown filter '" + filter + "'");
  }
  return Status::Ok();
}

}  // namespace

Status DecodeMeshoptViews(tinygltf::Model* m, int* decoded) {
  *decoded = 0;
  const bool khr_view = std::any_of(m->bufferViews.begin(), m->bufferViews.end(), [](const tinygltf::BufferView& v) {
    return v.extensions.count("KHR_meshopt_compression") > 0;
  });
  if (khr_view || std::find(m->extensionsUsed.begin(), m->extensionsUsed.end(), "KHR_meshopt_compression") !=
                      m->extensionsUsed.end()) {
    return Unsupported("the input uses KHR_meshopt_compression, which this build's libmeshoptimizer cannot decode; "
                       "write it with EXT_meshopt_compression (for example gltfpack -cc) or decompress it first");
  }
  tinygltf::Buffer plain;
  const int plain_index = int(m->buffers.size());
  for (size_t i = 0; i < m->bufferViews.size(); ++i) {
    tinygltf::BufferView& v = m->bufferViews[i];
    if (!v.extensions.count(kMeshoptExtensionName)) continue;
    std::vector<uint8_t> bytes;
    SM_RETURN_IF_ERROR(DecodeView(*m, int(i), &bytes));
    while (plain.data.size() % 4) plain.data.push_back(0);
    v.buffer = plain_index;
    v.byteOffset = plain.data.size();
    v.byteLength = bytes.size();
    plain.data.insert(plain.data.end(), bytes.begin(), bytes.end());
    v.extensions.erase(kMeshoptExtensionName);
    ++*decoded;
  }
  if (*decoded == 0) return Status::Ok();
  m->buffers.push_back(std::move(plain));
  RemoveExtensionName(&m->extensionsUsed, kMeshoptExtensionName);
  RemoveExtensionName(&m->extensionsRequired, kMeshoptExtensionName);
  // The fallback buffers have no data; nothing refers to them any more.
  for (tinygltf::Buffer& b : m->buffers) b.extensions.erase(kMeshoptExtensionName);
  return Status::Ok();
}

std::vector<uint8_t> MeshoptEncodeAttributes(const std::vector<uint8_t>& bytes, size_t count, int stride) {
  std::vector<uint8_t> out(meshopt_encodeVertexBufferBound(count, size_t(stride)));
  out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), bytes.data(), count, size_t(stride)));
  return out;
}

Status PlanAnimationCompression(tinygltf::Model* m, const AnimationBits& bits, PendingData* pending,
                                AnimationCompressionReport* report) {
  if (bits.rotation != 0 && (bits.rotation < 4 || bits.rotation > 16)) {
    return InvalidArgument("rotation bits must be 0 (exact) or 4..16, not " + std::to_string(bits.rotation));
  }
  for (int b : {bits.translation, bits.scale}) {
    if (b < 0 || b > 24) return InvalidArgument("translation and scale bits must be 0 (exact) or 1..24, not " + std::to_string(b));
  }
  // How each accessor is used: by animation (with the channel paths and
  // interpolations of its samplers), by skins, by anything else.
  struct Use {
    bool other = false, input = false, matrices = false;
    std::set<std::string> paths;  // of channels whose sampler outputs it
    bool cubic = false;
  };
  std::vector<Use> uses(m->accessors.size());
  auto at = [&](int a) -> Use* { return a >= 0 && size_t(a) < uses.size() ? &uses[a] : nullptr; };
  for (const auto& mesh : m->meshes) {
    for (const auto& p : mesh.primitives) {
      for (const auto& [k, a] : p.attributes) if (Use* u = at(a)) u->other = true;
      if (Use* u = at(p.indices)) u->other = true;
      for (const auto& t : p.targets) {
        for (const auto& [k, a] : t) if (Use* u = at(a)) u->other = true;
      }
    }
  }
  for (const auto& s : m->skins) if (Use* u = at(s.inverseBindMatrices)) u->matrices = true;
  for (const auto& an : m->animations) {
    for (const auto& s : an.samplers) {
      if (Use* u = at(s.input)) u->input = true;
    }
    for (const auto& c : an.channels) {
      if (c.sampler < 0 || size_t(c.sampler) >= an.samplers.size()) continue;
      const auto& s = an.samplers[c.sampler];
      if (Use* u = at(s.output)) {
        u->paths.insert(c.target_path);
        if (s.interpolation == "CUBICSPLINE") u->cubic = true;
      }
    }
    // A sampler no channel uses keeps its output as it is.
    for (const auto& s : an.samplers) {
      if (Use* u = at(s.output); u != nullptr && u->paths.empty()) u->other = true;
    }
  }

  // Group by (filter, stride): one compressed view per group. Accessors
  // change only once their group is known to pay for its JSON.
  struct Candidate {
    int accessor;
    std::vector<uint8_t> data;
    bool quaternion = false;
    std::vector<double> min, max;
  };
  struct Group {
    PendingData::MeshoptView view;
    std::vector<Candidate> members;
  };
  std::map<std::pair<std::string, int>, Group> groups;
  for (size_t i = 0; i < m->accessors.size(); ++i) {
    const Use& u = uses[i];
    const int kinds = int(u.input) + int(u.matrices) + int(!u.paths.empty());
    if (kinds == 0) continue;
    const tinygltf::Accessor& a = m->accessors[i];
    const std::string name = "accessor " + std::to_string(i);
    if (u.other || kinds > 1 || u.paths.size() > 1) {
      report->notes.push_back(name + ": also used elsewhere; stored as it was");
      continue;
    }
    if (a.bufferView < 0 || a.count == 0) continue;
    const int elem = ComponentSize(a.componentType) * ComponentCount(a.type);
    if (elem == 0 || elem % 4 != 0 || elem > 256) {
      report->notes.push_back(name + ": " + std::to_string(elem) +
                              "-byte elements (the codec takes multiples of 4); stored as it was");
      continue;
    }
    Result<std::vector<uint8_t>> bytes = ReadAccessorBytes(*m, int(i));
    if (!bytes.ok()) return bytes.status();
    Candidate c;
    c.accessor = int(i);
    c.data = std::move(*bytes);
    const bool floats = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const std::string path = u.paths.empty() ? "" : *u.paths.begin();
    std::string filter = "NONE";
    int stride = elem;
    if (floats && path == "rotation" && a.type == TINYGLTF_TYPE_VEC4 && !u.cubic && bits.rotation > 0) {
      filter = "QUATERNION";
      stride = 8;
      std::vector<float> q(a.count * 4);
      std::memcpy(q.data(), c.data.data(), c.data.size());
      // The filter wants unit quaternions; animation data may be slightly off.
      for (size_t k = 0; k < a.count; ++k) {
        float* p = &q[k * 4];
        const double n = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2] + double(p[3]) * p[3]);
        if (n > 0 && std::isfinite(n)) {
          for (int k2 = 0; k2 < 4; ++k2) p[k2] = float(p[k2] / n);
        } else {
          p[0] = p[1] = p[2] = 0;
          p[3] = 1;
        }
      }
      c.data.assign(a.count * 8, 0);
      meshopt_encodeFilterQuat(c.data.data(), a.count, 8, bits.rotation, q.data());
      c.quaternion = true;
    } else if (floats && (path == "translation" || path == "scale" || (path == "rotation" && u.cubic))) {
      // Cubic-spline rotations (their tangents are not unit quaternions):
      // the exponential filter, 4 mantissa bits more than --qar.
      const int b = path == "scale"      ? bits.scale
                    : path == "rotation" ? (bits.rotation > 0 ? std::min(24, bits.rotation + 4) : 0)
                                         : bits.translation;
      std::vector<float> f(c.data.size() / 4);
      std::memcpy(f.data(), c.data.data(), c.data.size());
      const bool finite = std::all_of(f.begin(), f.end(), [](float x) { return std::isfinite(x); });
      if (b > 0 && finite) {
        filter = "EXPONENTIAL";
        meshopt_encodeFilterExp(c.data.data(), a.count, size_t(stride), b, f.data());
      }
    }
    // What a decoder gets, for the bounds.
    if (!a.minValues.empty() || !a.maxValues.empty()) {
      std::vector<uint8_t> back = c.data;
      if (filter == "QUATERNION") meshopt_decodeFilterQuat(back.data(), a.count, 8);
      if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(back.data(), a.count, size_t(stride));
      ComputeMinMaxBytes(back, c.quaternion ? TINYGLTF_COMPONENT_TYPE_SHORT : a.componentType,
                         ComponentCount(a.type), c.quaternion || a.normalized, &c.min, &c.max);
    }
    Group& g = groups[{filter, stride}];
    g.view.filter = filter;
    g.view.stride = stride;
    g.view.accessors.emplace_back(int(i), g.view.bytes.size());
    g.view.count += a.count;
    g.view.bytes.insert(g.view.bytes.end(), c.data.begin(), c.data.end());
    g.members.push_back(std::move(c));
  }

  // A compressed view costs about this much JSON (its extension object),
  // and the fallback buffer and extension names about as much again.
  constexpr size_t kViewJson = 160, kModelJson = 160;
  std::vector<Group*> kept;
  size_t saved = 0, candidates = 0;
  for (auto& [key, g] : groups) {
    g.view.compressed = MeshoptEncodeAttributes(g.view.bytes, g.view.count, g.view.stride);
    candidates += g.members.size();
    if (g.view.compressed.size() + kViewJson < g.view.bytes.size()) {
      kept.push_back(&g);
      saved += g.view.bytes.size() - g.view.compressed.size() - kViewJson;
    }
  }
  if (kept.empty() || saved < kModelJson) {
    if (candidates > 0) {
      report->notes.push_back("--compress-animation: " + std::to_string(candidates) +
                              " animation and skin accessors stayed as they were (too little data to gain from "
                              "compression)");
    }
    return Status::Ok();
  }
  for (Group* g : kept) {
    for (const Candidate& c : g->members) {
      tinygltf::Accessor& a = m->accessors[c.accessor];
      report->raw_bytes += size_t(ComponentSize(a.componentType) * ComponentCount(a.type)) * a.count;
      if (c.quaternion) {
        a.componentType = TINYGLTF_COMPONENT_TYPE_SHORT;
        a.normalized = true;
      }
      if (!c.min.empty()) {
        a.minValues = c.min;
        a.maxValues = c.max;
      }
      a.sparse.isSparse = false;
      ++report->accessors;
    }
    report->compressed_bytes += g->view.compressed.size();
    pending->meshopt_views.push_back(std::move(g->view));
  }
  return Status::Ok();
}

}  // namespace splinemesh
