// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
#include "test_assets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "issues.h"

namespace splinemesh::validator::test {

namespace {

// push_back rather than insert({...}): GCC 12 warns falsely about the latter.
void AddVertex(Mesh* m, float x, float y, float z) {
  m->positions.push_back(x);
  m->positions.push_back(y);
  m->positions.push_back(z);
}
void AddFace(Mesh* m, uint32_t a, uint32_t b, uint32_t c) {
  m->indices.push_back(a);
  m->indices.push_back(b);
  m->indices.push_back(c);
}

void Append(std::vector<uint8_t>* out, const void* data, size_t size) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}

void PadTo4(std::vector<uint8_t>* out, uint8_t fill) {
  while (out->size() % 4 != 0) out->push_back(fill);
}

void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}

// Appends a buffer view over [offset, offset + size) of buffer 0.
size_t AddView(Json* gltf, size_t offset, size_t size, int target = 0) {
  Json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}};
  if (target != 0) view["target"] = target;
  (*gltf)["bufferViews"].push_back(view);
  return (*gltf)["bufferViews"].size() - 1;
}

}  // namespace

Mesh Tetrahedron() {
  Mesh m;
  AddVertex(&m, 1, 1, 1);
  AddVertex(&m, -1, -1, 1);
  AddVertex(&m, -1, 1, -1);
  AddVertex(&m, 1, -1, -1);
  AddFace(&m, 0, 1, 2);
  AddFace(&m, 0, 3, 1);
  AddFace(&m, 0, 2, 3);
  AddFace(&m, 1, 3, 2);
  return m;
}

Mesh Icosahedron() {
  Mesh m;
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  const float v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : v) AddVertex(&m, p[0], p[1], p[2]);
  const uint32_t f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (const auto& tri : f) AddFace(&m, tri[0], tri[1], tri[2]);
  return m;
}

Mesh Grid(int nx, int ny) {
  Mesh m;
  for (int y = 0; y <= ny; ++y) {
    for (int x = 0; x <= nx; ++x) AddVertex(&m, float(x), float(y), 0.05f * float((x * 7 + y * 3) % 5));
  }
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const uint32_t a = uint32_t(y * (nx + 1) + x), b = a + 1, c = a + uint32_t(nx) + 2, d = a + uint32_t(nx) + 1;
      AddFace(&m, a, b, c);
      AddFace(&m, a, c, d);
    }
  }
  return m;
}

Asset MakeAsset(const Mesh& mesh, const AssetOptions& options) {
  Asset a;
  auto encoded = Encode(mesh, options.codec);
  EXPECT_TRUE(encoded.ok()) << encoded.status().ToString();
  a.stream = encoded->bytes;
  auto decoded = Decode(a.stream.data(), a.stream.size());
  EXPECT_TRUE(decoded.ok()) << decoded.status().ToString();
  a.decoded = decoded.value();
  const size_t nv = a.decoded.num_vertices(), nf = a.decoded.num_faces();

  Json& g = a.gltf;
  g["asset"] = {{"version", "2.0"}, {"generator", "splinemesh validator_test"}};
  g["extensionsUsed"] = {std::string(kExtensionName)};
  if (options.required) g["extensionsRequired"] = {std::string(kExtensionName)};
  g["bufferViews"] = Json::array();
  g["accessors"] = Json::array();

  a.stream_offset = 0;
  Append(&a.bin, a.stream.data(), a.stream.size());
  AddView(&g, 0, a.stream.size());
  PadTo4(&a.bin, 0);

  // Bounds of the decoded positions, as the converter writes them.
  std::vector<float> lo(3, 0), hi(3, 0);
  for (size_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      const float x = a.decoded.positions[3 * v + k];
      lo[k] = v == 0 ? x : std::min(lo[k], x);
      hi[k] = v == 0 ? x : std::max(hi[k], x);
    }
  }
  Json position = {{"componentType", 5126}, {"count", nv}, {"type", "VEC3"}, {"min", lo}, {"max", hi}};
  Json indices = {{"componentType", options.index_component_type}, {"count", 3 * nf}, {"type", "SCALAR"}};

  Json attributes = {{"POSITION", 0}};
  if (options.normals) {
    const size_t offset = a.bin.size();
    for (size_t v = 0; v < nv; ++v) {
      const float* p = &a.decoded.positions[3 * v];
      const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      for (int k = 0; k < 3; ++k) {
        const float n = len > 0 ? p[k] / len : (k == 2 ? 1.0f : 0.0f);
        Append(&a.bin, &n, 4);
      }
    }
    AddView(&g, offset, nv * 12, 34962);
  }
  if (options.fallback) {
    size_t offset = a.bin.size();
    Append(&a.bin, a.decoded.positions.data(), a.decoded.positions.size() * 4);
    position["bufferView"] = AddView(&g, offset, nv * 12, 34962);
    offset = a.bin.size();
    const int size = options.index_component_type == 5121 ? 1 : options.index_component_type == 5123 ? 2 : 4;
    for (uint32_t i : a.decoded.indices) Append(&a.bin, &i, size_t(size));  // little-endian host
    indices["bufferView"] = AddView(&g, offset, a.decoded.indices.size() * size_t(size), 34963);
    PadTo4(&a.bin, 0);
  }
  g["accessors"].push_back(position);
  g["accessors"].push_back(indices);
  if (options.normals) {
    g["accessors"].push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}});
    attributes["NORMAL"] = 2;
  }
  g["buffers"] = {{{"byteLength", a.bin.size()}}};
  Json ext = {{"bufferView", 0}, {"attributes", {{"POSITION", 0}}}, {"mode", "tg"}};
  Json primitive = {{"attributes", attributes}, {"indices", 1}, {"mode", 4},
                    {"extensions", {{std::string(kExtensionName), ext}}}};
  g["meshes"] = {{{"primitives", {primitive}}}};
  g["nodes"] = {{{"mesh", 0}}};
  g["scenes"] = {{{"nodes", {0}}}};
  g["scene"] = 0;
  return a;
}

Asset AttributeAsset() {
  Mesh m = Tetrahedron();
  MeshAttribute normal{AttributeKind::kNormal, ComponentType::kFloat, false, 3, 10, {}};
  MeshAttribute uv{AttributeKind::kTexcoord, ComponentType::kFloat, false, 2, 12, {}};
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    normal.values.insert(normal.values.end(), {0.0, 0.0, 1.0});
    uv.values.insert(uv.values.end(), {0.25 * v, 0.5});
  }
  m.attributes = {normal, uv};
  Asset a = MakeAsset(m);
  a.gltf["meshes"][0]["primitives"][0]["extensions"][kExtensionName]["attributes"]["NORMAL"] = 1;
  a.gltf["accessors"][2].erase("bufferView");
  return a;
}

std::string Base64(const std::vector<uint8_t>& bytes) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::vector<uint8_t> ToGltf(const Asset& asset) {
  Json g = asset.gltf;
  if (g.contains("buffers") && g["buffers"].is_array() && !g["buffers"].empty() && g["buffers"][0].is_object() &&
      !g["buffers"][0].contains("uri")) {
    g["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64(asset.bin);
  }
  const std::string text = g.dump(1);
  return std::vector<uint8_t>(text.begin(), text.end());
}

std::vector<uint8_t> JsonChunkData(const Asset& asset) {
  const std::string text = asset.gltf.dump();
  std::vector<uint8_t> d(text.begin(), text.end());
  PadTo4(&d, ' ');
  return d;
}

std::vector<uint8_t> BinChunkData(const Asset& asset) {
  std::vector<uint8_t> d = asset.bin;
  PadTo4(&d, 0);
  return d;
}

std::vector<uint8_t> ToGlb(const Asset& asset, size_t extra_bin) {
  Chunk bin{kBinChunk, BinChunkData(asset)};
  bin.data.resize(bin.data.size() + extra_bin, 0);
  return AssembleGlb({{kJsonChunk, JsonChunkData(asset)}, bin});
}

const char kKhronosValidatorDir[] = SPLINEMESH_SOURCE_DIR "/tools/gltf-validator";

bool KhronosValidatorAvailable() {
  std::error_code ec;
  return std::filesystem::exists(std::string(kKhronosValidatorDir) + "/node_modules/gltf-validator/package.json", ec) &&
         std::system("node --version > /dev/null 2>&1") == 0;
}

std::vector<uint8_t> AssembleGlb(const std::vector<Chunk>& chunks, int64_t declared_length) {
  std::vector<uint8_t> out;
  PutU32(&out, 0x46546C67);
  PutU32(&out, 2);
  PutU32(&out, 0);  // patched below
  for (const Chunk& c : chunks) {
    PutU32(&out, uint32_t(c.data.size()));
    PutU32(&out, c.type);
    out.insert(out.end(), c.data.begin(), c.data.end());
  }
  const uint32_t length = declared_length >= 0 ? uint32_t(declared_length) : uint32_t(out.size());
  for (int i = 0; i < 4; ++i) out[8 + i] = uint8_t(length >> (8 * i));
  return out;
}

ValidationReport ValidateChecked(const std::vector<uint8_t>& bytes, const std::string& uri,
                                 const std::string& base_dir, const Json* parsed, const ValidateOptions& options) {
  ValidateOptions o = options;
  o.write_timestamp = false;
  ValidationReport r = ValidateBytes(bytes.data(), bytes.size(), uri, base_dir, o);
  int counts[4] = {0, 0, 0, 0};
  for (const ValidationMessage& m : r.messages) {
    ++counts[int(m.severity)];
    const IssueType* t = FindIssueType(m.code);
    EXPECT_NE(t, nullptr) << m.code;
    if (t == nullptr) continue;
    EXPECT_EQ(m.severity, t->severity) << m.code;
    EXPECT_NE(m.pointer.has_value(), m.offset.has_value()) << m.code;
    EXPECT_EQ(m.pointer.has_value(), t->location == LocationKind::kPointer) << m.code;
    // No placeholder of the template is left unfilled.
    for (const char* at = std::strchr(t->message, '{'); at != nullptr; at = std::strchr(at + 1, '{')) {
      const char* close = std::strchr(at, '}');
      if (close == nullptr) break;
      EXPECT_EQ(m.message.find(std::string(at, close + 1)), std::string::npos) << m.code << ": " << m.message;
    }
    if (m.offset) {
      EXPECT_LE(*m.offset, bytes.size()) << m.code;
    }
    if (m.pointer && parsed != nullptr) {
      bool resolves = false;
      try {
        resolves = parsed->contains(Json::json_pointer(*m.pointer));
      } catch (const std::exception&) {
      }
      EXPECT_TRUE(resolves) << m.code << " at unresolvable pointer " << *m.pointer;
    }
  }
  if (!r.truncated) {
    EXPECT_EQ(counts[0], r.num_errors);
    EXPECT_EQ(counts[1], r.num_warnings);
    EXPECT_EQ(counts[2], r.num_infos);
    EXPECT_EQ(counts[3], r.num_hints);
  }
  EXPECT_EQ(HasErrors(r), r.num_errors > 0);
  const std::string report_json = ReportToJson(r);
  EXPECT_TRUE(Json::accept(report_json)) << report_json;
  EXPECT_FALSE(ReportToText(r).empty());
  return r;
}

ValidationReport ValidateGltf(const Asset& asset) {
  return ValidateChecked(ToGltf(asset), "test.gltf", "", &asset.gltf);
}

ValidationReport ValidateGlb(const Asset& asset) { return ValidateChecked(ToGlb(asset), "test.glb", "", &asset.gltf); }

std::vector<std::string> Issues(const ValidationReport& report) {
  std::vector<std::string> out;
  for (const ValidationMessage& m : report.messages) {
    out.push_back(m.code + "@" + (m.pointer ? *m.pointer : std::to_string(m.offset.value_or(0))));
  }
  return out;
}

}  // namespace splinemesh::validator::test
