// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// glTF round trips of every asset in ../shared/gltf and of every mesh in
// ../shared/meshes: same primitives, materials, nodes, animations and skins;
// every attribute preserved per vertex; every file written passes the
// Khronos glTF-Validator with no error the input did not already have.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "commands.h"
#include "gltf_io.h"
#include "gltf_transcode.h"
#include "khronos_validator.h"
#include "mesh_io.h"
#include "test_paths.h"
#include "validate.h"

namespace splinemesh {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("splinemesh_test_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::array<uint32_t, 3> Rotated(uint32_t a, uint32_t b, uint32_t c) {
  if (b < a && b <= c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

size_t ElementSize(const tinygltf::Accessor& a) { return size_t(ComponentSize(a.componentType) * ComponentCount(a.type)); }

// Compares one primitive of the reference (plain input) with the decoded one.
void ComparePrimitive(const tinygltf::Model& ref, const tinygltf::Primitive& rp, const tinygltf::Model& got,
                      const tinygltf::Primitive& gp, const PrimitiveReport& rep) {
  EXPECT_EQ(rp.material, gp.material);
  ASSERT_EQ(rp.attributes.size(), gp.attributes.size());
  ASSERT_EQ(rp.targets.size(), gp.targets.size());
  if (!rep.compressed) {
    EXPECT_EQ(rp.mode, gp.mode);
    for (const auto& [name, acc] : rp.attributes) {
      ASSERT_TRUE(gp.attributes.count(name)) << name;
      EXPECT_EQ(*ReadAccessorBytes(ref, acc), *ReadAccessorBytes(got, gp.attributes.at(name))) << name;
    }
    return;
  }
  const std::vector<uint32_t>& order = rep.vertex_order;
  // Every attribute, per vertex, exactly (POSITION within the quantization step).
  auto check_attributes = [&](const std::map<std::string, int>& ra, const std::map<std::string, int>& ga,
                              const std::string& prefix) {
    for (const auto& [name, acc] : ra) {
      ASSERT_TRUE(ga.count(name)) << name;
      const tinygltf::Accessor& a = ref.accessors[acc];
      const tinygltf::Accessor& b = got.accessors[ga.at(name)];
      ASSERT_EQ(b.count, order.size()) << name;
      if (name == "POSITION" && &ra == &rp.attributes) {
        auto pr = ReadAccessorFloats(ref, acc);
        auto pg = ReadAccessorFloats(got, ga.at(name));
        ASSERT_TRUE(pr.ok() && pg.ok());
        float extent = 0;
        for (int k = 0; k < 3; ++k) extent = std::max(extent, float(a.maxValues[k] - a.minValues[k]));
        const float tol = 0.5f * extent / 4095.0f + 1e-6f;
        for (size_t i = 0; i < order.size(); ++i) {
          for (int k = 0; k < 3; ++k) ASSERT_NEAR((*pg)[3 * i + k], (*pr)[3 * order[i] + k], tol) << "vertex " << i;
        }
        continue;
      }
      auto br = ReadAccessorBytes(ref, acc);
      auto bg = ReadAccessorBytes(got, ga.at(name));
      ASSERT_TRUE(br.ok() && bg.ok());
      ASSERT_EQ(a.componentType, b.componentType);
      ASSERT_EQ(a.type, b.type);
      const size_t e = ElementSize(a);
      // Attributes of the stream: within their quantization bound (exact
      // when quantized with 0 bits, and integers always).
      const AttributeStats* coded = nullptr;
      for (const auto& [semantic, st] : rep.attributes) {
        if (semantic == prefix + name) coded = &st;
      }
      if (coded != nullptr && coded->bits > 0) {
        auto fr = ReadAccessorFloats(ref, acc);
        auto fg = ReadAccessorFloats(got, ga.at(name));
        ASSERT_TRUE(fr.ok() && fg.ok());
        const size_t c = size_t(ComponentCount(a.type));
        std::vector<double> lo(c, 1e300), hi(c, -1e300);
        for (size_t i = 0; i < fr->size(); ++i) {
          lo[i % c] = std::min(lo[i % c], double((*fr)[i]));
          hi[i % c] = std::max(hi[i % c], double((*fr)[i]));
        }
        double range = 0;
        for (size_t j = 0; j < c; ++j) range = std::max(range, hi[j] - lo[j]);
        for (size_t i = 0; i < order.size(); ++i) {
          const float* x = &(*fr)[order[i] * c];
          const float* y = &(*fg)[i * c];
          if (coded->kind == AttributeKind::kNormal || coded->kind == AttributeKind::kTangent) {
            double dot = 0, lx = 0, ly = 0;
            for (int j = 0; j < 3; ++j) {
              dot += double(x[j]) * y[j];
              lx += double(x[j]) * x[j];
              ly += double(y[j]) * y[j];
            }
            if (lx > 0) {
              const double angle = std::acos(std::min(1.0, dot / std::sqrt(lx * ly))) * 180 / 3.14159265358979;
              ASSERT_LE(angle, 0.2 * std::ldexp(1.0, 10 - coded->bits)) << name << " vertex " << i;
            }
            if (c == 4) {
              ASSERT_EQ(x[3] < 0, y[3] < 0) << name << " vertex " << i;
            }
          } else {
            const double half = 0.5 * range / double((1 << coded->bits) - 1) *
                                (coded->kind == AttributeKind::kWeights ? double(c) : 1.0);
            for (size_t j = 0; j < c; ++j) {
              ASSERT_LE(std::abs(double(x[j]) - double(y[j])), half * 1.001 + 1e-6 * std::abs(double(x[j])) + 1e-7)
                  << name << " vertex " << i;
            }
          }
        }
        continue;
      }
      for (size_t i = 0; i < order.size(); ++i) {
        ASSERT_EQ(std::memcmp(&(*bg)[i * e], &(*br)[order[i] * e], e), 0) << name << " vertex " << i;
      }
    }
  };
  check_attributes(rp.attributes, gp.attributes, "");
  for (size_t t = 0; t < rp.targets.size(); ++t) {
    check_attributes(rp.targets[t], gp.targets[t], "targets/" + std::to_string(t) + "/");
  }
  if (rp.mode == TINYGLTF_MODE_POINTS) {
    // Points: every point, in decoded order, and no indices.
    EXPECT_EQ(gp.mode, TINYGLTF_MODE_POINTS);
    EXPECT_LT(gp.indices, 0);
    EXPECT_EQ(order.size(), ref.accessors[rp.attributes.at("POSITION")].count);
    std::vector<uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i) << "each point once";
    return;
  }
  // Triangles, exactly.
  std::vector<uint32_t> ri;
  if (rp.indices >= 0) {
    ri = *ReadIndices(ref, rp.indices);
  } else {
    for (uint32_t i = 0; i < ref.accessors[rp.attributes.at("POSITION")].count; ++i) ri.push_back(i);
  }
  if (rp.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    std::vector<uint32_t> list;
    for (size_t i = 2; i < ri.size(); ++i) {
      if (i % 2 == 0) list.insert(list.end(), {ri[i - 2], ri[i - 1], ri[i]});
      else list.insert(list.end(), {ri[i - 1], ri[i - 2], ri[i]});
    }
    ri.swap(list);
  }
  const std::vector<uint32_t> gi = *ReadIndices(got, gp.indices);
  ASSERT_EQ(gi.size(), rep.face_map.size() * 3);
  if (rp.mode == TINYGLTF_MODE_TRIANGLES || rp.mode < 0) {
    ASSERT_EQ(gi.size(), ri.size());
  }
  for (size_t j = 0; j < rep.face_map.size(); ++j) {
    const uint32_t f = rep.face_map[j];
    ASSERT_EQ(Rotated(order[gi[3 * j]], order[gi[3 * j + 1]], order[gi[3 * j + 2]]),
              Rotated(ri[3 * f], ri[3 * f + 1], ri[3 * f + 2]))
        << "face " << j;
  }
}

// Field by field: tinygltf's operator== also compares its legacy parameter
// maps, which depend on how the JSON spelled default values.
void CompareMaterials(const tinygltf::Model& ref, const tinygltf::Model& got) {
  ASSERT_EQ(ref.materials.size(), got.materials.size());
  for (size_t i = 0; i < ref.materials.size(); ++i) {
    SCOPED_TRACE("material " + std::to_string(i));
    const tinygltf::Material& a = ref.materials[i];
    const tinygltf::Material& b = got.materials[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.pbrMetallicRoughness.baseColorFactor, b.pbrMetallicRoughness.baseColorFactor);
    EXPECT_EQ(a.pbrMetallicRoughness.metallicFactor, b.pbrMetallicRoughness.metallicFactor);
    EXPECT_EQ(a.pbrMetallicRoughness.roughnessFactor, b.pbrMetallicRoughness.roughnessFactor);
    EXPECT_EQ(a.pbrMetallicRoughness.baseColorTexture.index, b.pbrMetallicRoughness.baseColorTexture.index);
    EXPECT_EQ(a.pbrMetallicRoughness.baseColorTexture.texCoord, b.pbrMetallicRoughness.baseColorTexture.texCoord);
    EXPECT_EQ(a.pbrMetallicRoughness.metallicRoughnessTexture.index,
              b.pbrMetallicRoughness.metallicRoughnessTexture.index);
    EXPECT_EQ(a.normalTexture.index, b.normalTexture.index);
    EXPECT_EQ(a.normalTexture.scale, b.normalTexture.scale);
    EXPECT_EQ(a.occlusionTexture.index, b.occlusionTexture.index);
    EXPECT_EQ(a.emissiveTexture.index, b.emissiveTexture.index);
    EXPECT_EQ(a.emissiveFactor, b.emissiveFactor);
    EXPECT_EQ(a.alphaMode, b.alphaMode);
    EXPECT_EQ(a.alphaCutoff, b.alphaCutoff);
    EXPECT_EQ(a.doubleSided, b.doubleSided);
    EXPECT_TRUE(a.extensions == b.extensions);
    EXPECT_TRUE(a.extras == b.extras);
  }
}

void CompareModels(const tinygltf::Model& ref, const tinygltf::Model& got, const TranscodeReport& report) {
  ASSERT_EQ(ref.meshes.size(), got.meshes.size());
  size_t k = 0;
  for (size_t m = 0; m < ref.meshes.size(); ++m) {
    ASSERT_EQ(ref.meshes[m].primitives.size(), got.meshes[m].primitives.size());
    EXPECT_EQ(ref.meshes[m].weights, got.meshes[m].weights);
    for (size_t p = 0; p < ref.meshes[m].primitives.size(); ++p, ++k) {
      SCOPED_TRACE("mesh " + std::to_string(m) + " primitive " + std::to_string(p));
      ASSERT_LT(k, report.primitives.size());
      ComparePrimitive(ref, ref.meshes[m].primitives[p], got, got.meshes[m].primitives[p], report.primitives[k]);
    }
  }
  CompareMaterials(ref, got);
  EXPECT_TRUE(ref.nodes == got.nodes);
  EXPECT_TRUE(ref.scenes == got.scenes);
  EXPECT_EQ(ref.defaultScene, got.defaultScene);
  EXPECT_TRUE(ref.textures == got.textures);
  EXPECT_TRUE(ref.samplers == got.samplers);
  EXPECT_TRUE(ref.cameras == got.cameras);
  EXPECT_EQ(ref.images.size(), got.images.size());
  ASSERT_EQ(ref.skins.size(), got.skins.size());
  for (size_t s = 0; s < ref.skins.size(); ++s) {
    EXPECT_EQ(ref.skins[s].joints, got.skins[s].joints);
    EXPECT_EQ(ref.skins[s].skeleton, got.skins[s].skeleton);
    if (ref.skins[s].inverseBindMatrices >= 0) {
      EXPECT_EQ(*ReadAccessorBytes(ref, ref.skins[s].inverseBindMatrices),
                *ReadAccessorBytes(got, got.skins[s].inverseBindMatrices));
    }
  }
  ASSERT_EQ(ref.animations.size(), got.animations.size());
  for (size_t a = 0; a < ref.animations.size(); ++a) {
    const auto& ra = ref.animations[a];
    const auto& ga = got.animations[a];
    ASSERT_EQ(ra.channels.size(), ga.channels.size());
    ASSERT_EQ(ra.samplers.size(), ga.samplers.size());
    for (size_t c = 0; c < ra.channels.size(); ++c) {
      EXPECT_EQ(ra.channels[c].sampler, ga.channels[c].sampler);
      EXPECT_EQ(ra.channels[c].target_node, ga.channels[c].target_node);
      EXPECT_EQ(ra.channels[c].target_path, ga.channels[c].target_path);
    }
    for (size_t s = 0; s < ra.samplers.size(); ++s) {
      EXPECT_EQ(ra.samplers[s].interpolation, ga.samplers[s].interpolation);
      EXPECT_EQ(*ReadAccessorBytes(ref, ra.samplers[s].input), *ReadAccessorBytes(got, ga.samplers[s].input));
      EXPECT_EQ(*ReadAccessorBytes(ref, ra.samplers[s].output), *ReadAccessorBytes(got, ga.samplers[s].output));
    }
  }
}

// Our own validator finds no error in what the converter wrote.
void ExpectOwnValidatorClean(const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    auto report = validator::ValidateFile(f);
    ASSERT_TRUE(report.ok()) << report.status().ToString();
    EXPECT_FALSE(validator::HasErrors(*report)) << validator::ReportToText(*report);
  }
}

// Errors of the Khronos validator on `files`, minus those it also reports
// on `input` (an input's own faults, such as a missing image, carry over).
void ExpectKhronosClean(const std::string& input, const std::vector<std::string>& files) {
  if (!test::KhronosValidatorAvailable()) {
    if (test::KhronosValidatorRequired()) FAIL() << "the Khronos glTF-Validator is required but not installed";
    return;
  }
  std::vector<std::string> all = files;
  all.push_back(input);
  auto reports = test::RunKhronosValidator(all);
  const test::KhronosReport& in = reports[input];
  for (const std::string& f : files) {
    for (const std::string& e : reports[f].errors) {
      EXPECT_TRUE(in.errors.count(e)) << f << ": " << e;
    }
  }
}

// The complete report (`splinemesh validate`) of each compressed file has
// exactly the errors the Khronos validator finds in `decoded`, its decoded
// copy written by the converter: the same codes and as many (not the same
// pointers: decoding renumbers buffer views and accessors).
void ExpectCompleteReport(const std::vector<std::string>& compressed, const std::string& decoded) {
  if (!test::KhronosValidatorAvailable()) {
    if (test::KhronosValidatorRequired()) FAIL() << "the Khronos glTF-Validator is required but not installed";
    return;
  }
  std::set<std::string> khronos;
  const auto reports = test::RunKhronosValidator({decoded});
  for (const std::string& e : reports.at(decoded).errors) {
    khronos.insert(e.substr(0, e.find(' ')));
  }
  for (const std::string& f : compressed) {
    SCOPED_TRACE(f);
    validator::ValidateOptions options;
    options.core_rules = true;
    options.khronos_validator = test::SourceDir() + "/tools/gltf-validator";
    auto complete = validator::ValidateFile(f, options);
    ASSERT_TRUE(complete.ok());
    ASSERT_EQ(complete->core.state, validator::CoreCheck::State::kChecked) << complete->core.reason;
    EXPECT_EQ(complete->core.decoded_copy, !complete->info.compressed_primitives.empty());
    std::set<std::string> merged;
    for (const validator::ValidationMessage& m : complete->messages) {
      if (m.severity == validator::Severity::kError) merged.insert(m.code);
    }
    EXPECT_EQ(merged, khronos) << validator::ReportToText(*complete);
    EXPECT_EQ(complete->num_errors, reports.at(decoded).num_errors) << validator::ReportToText(*complete);
  }
}

TEST(Converter, SharedGltfAssetsRoundTrip) {
  const std::vector<std::string> assets = test::FilesWithExtensions(test::SharedDir() + "/gltf", {".gltf", ".glb"});
  if (assets.empty()) GTEST_SKIP() << "no glTF assets in " << test::SharedDir() << "/gltf";
  const std::string dir = TempDir("gltf");
  int converted = 0;
  for (const std::string& path : assets) {
    SCOPED_TRACE(path);
    auto loaded = LoadGltf(path);
    if (!loaded.ok()) {
      // Assets whose buffers are missing from ../shared cannot be read; the
      // error must say which file is missing.
      EXPECT_NE(loaded.status().message().find("not found"), std::string::npos) << loaded.status().ToString();
      continue;
    }
    TranscodeReport ref_report;
    auto reference = DecodeModel(loaded->model, &ref_report);
    ASSERT_TRUE(reference.ok()) << reference.status().ToString();

    TranscodeReport report;
    auto encoded = EncodeModel(loaded->model, ModelEncodeOptions(), &report);
    ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
    // With every float attribute kept exact, the decoded attributes are the
    // input's bit for bit.
    {
      ModelEncodeOptions exact;
      exact.attribute_bits = {0, 0, 0, 0, 0, 0};
      TranscodeReport exact_report;
      auto e = EncodeModel(loaded->model, exact, &exact_report);
      ASSERT_TRUE(e.ok()) << e.status().ToString();
      TranscodeReport r;
      auto d = DecodeModel(*e, &r);
      ASSERT_TRUE(d.ok()) << d.status().ToString();
      CompareModels(*reference, *d, exact_report);
    }
    const std::string stem = dir + "/" + fs::path(path).stem().string();
    std::vector<std::string> notes;
    ASSERT_TRUE(SaveGltf(*encoded, stem + ".glb", &notes).ok());
    ASSERT_TRUE(SaveGltf(*encoded, stem + ".gltf", &notes).ok());

    for (const std::string& written : {stem + ".glb", stem + ".gltf"}) {
      auto back = LoadGltf(written);
      ASSERT_TRUE(back.ok()) << back.status().ToString();
      TranscodeReport dec_report;
      auto decoded = DecodeModel(back->model, &dec_report);
      ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
      CompareModels(*reference, *decoded, report);
      ASSERT_TRUE(SaveGltf(*decoded, stem + "_decoded.glb", &notes).ok());
    }
    ExpectKhronosClean(path, {stem + ".glb", stem + ".gltf", stem + "_decoded.glb"});
    ExpectOwnValidatorClean({stem + ".glb", stem + ".gltf"});
    ExpectCompleteReport({stem + ".glb", stem + ".gltf"}, stem + "_decoded.glb");
    ++converted;
  }
  EXPECT_GE(converted, 8);
}

// Appends `data` as a new accessor (and bufferView) of buffer 0.
template <typename T>
int AddAccessor(tinygltf::Model* m, const std::vector<T>& data, int component_type, int type, size_t count) {
  auto& buf = m->buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = data.size() * sizeof(T);
  const uint8_t* p = reinterpret_cast<const uint8_t*>(data.data());
  buf.insert(buf.end(), p, p + v.byteLength);
  m->bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = int(m->bufferViews.size() - 1);
  a.componentType = component_type;
  a.type = type;
  a.count = count;
  m->accessors.push_back(a);
  return int(m->accessors.size() - 1);
}

// A grid primitive with normals, a sparse texture coordinate accessor, a
// morph target, a second primitive sharing its vertex accessors, a triangle
// strip without indices and a point primitive.
tinygltf::Model EverythingModel() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.emplace_back();
  const int n = 12;
  std::vector<float> pos, nrm, uv, dpos;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      pos.insert(pos.end(), {float(x), float(y), 0.1f * float((x * y) % 7)});
      nrm.insert(nrm.end(), {0.0f, 0.0f, 1.0f});
      uv.insert(uv.end(), {float(x) / n, float(y) / n});
      dpos.insert(dpos.end(), {0.0f, 0.0f, 0.01f * float(x)});
    }
  }
  const size_t nv = pos.size() / 3;
  std::vector<uint16_t> idx, half;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const uint16_t a = uint16_t(y * (n + 1) + x), b = uint16_t(a + 1), c = uint16_t(a + n + 2), d = uint16_t(a + n + 1);
      idx.insert(idx.end(), {a, b, c, a, c, d});
      if (y < n / 2) half.insert(half.end(), {a, c, b, a, d, c});  // reversed, a different surface
    }
  }
  const int p = AddAccessor(&m, pos, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
  m.accessors[p].minValues = {0, 0, 0};
  m.accessors[p].maxValues = {double(n), double(n), 0.6};
  const int no = AddAccessor(&m, nrm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
  const int t = AddAccessor(&m, uv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, nv);
  // Sparse overrides of three texture coordinates.
  const std::vector<uint16_t> si = {3, 50, 100};
  const std::vector<float> sv = {0.5f, 0.5f, 0.25f, 0.75f, 1.0f, 0.0f};
  const int sia = AddAccessor(&m, si, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, si.size());
  const int sva = AddAccessor(&m, sv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 3);
  m.accessors[t].sparse.isSparse = true;
  m.accessors[t].sparse.count = 3;
  m.accessors[t].sparse.indices.bufferView = m.accessors[sia].bufferView;
  m.accessors[t].sparse.indices.byteOffset = 0;
  m.accessors[t].sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  m.accessors[t].sparse.values.bufferView = m.accessors[sva].bufferView;
  m.accessors[t].sparse.values.byteOffset = 0;
  m.accessors.resize(m.accessors.size() - 2);  // the helper accessors are not needed
  const int dp = AddAccessor(&m, dpos, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
  m.accessors[dp].minValues = {0, 0, 0};
  m.accessors[dp].maxValues = {0, 0, 0.12};
  const int ia = AddAccessor(&m, idx, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, idx.size());
  const int ha = AddAccessor(&m, half, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, half.size());

  tinygltf::Mesh mesh;
  tinygltf::Primitive a;
  a.mode = TINYGLTF_MODE_TRIANGLES;
  a.attributes = {{"POSITION", p}, {"NORMAL", no}, {"TEXCOORD_0", t}};
  a.indices = ia;
  a.targets.push_back({{"POSITION", dp}});
  a.material = -1;
  tinygltf::Primitive b = a;
  b.indices = ha;
  mesh.primitives = {a, b};
  mesh.weights = {0.5};
  m.meshes.push_back(mesh);

  // A strip without indices.
  std::vector<float> sp;
  for (int i = 0; i < 10; ++i) sp.insert(sp.end(), {float(i / 2), float(i % 2), 0.0f});
  const int spa = AddAccessor(&m, sp, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 10);
  m.accessors[spa].minValues = {0, 0, 0};
  m.accessors[spa].maxValues = {4, 1, 0};
  tinygltf::Mesh strip;
  tinygltf::Primitive s;
  s.mode = TINYGLTF_MODE_TRIANGLE_STRIP;
  s.attributes = {{"POSITION", spa}};
  strip.primitives = {s};
  m.meshes.push_back(strip);

  // Points.
  tinygltf::Mesh points;
  tinygltf::Primitive pt;
  pt.mode = TINYGLTF_MODE_POINTS;
  pt.attributes = {{"POSITION", spa}};
  points.primitives = {pt};
  m.meshes.push_back(points);

  for (int i = 0; i < 3; ++i) {
    tinygltf::Node node;
    node.mesh = i;
    node.translation = {double(20 * i), 0, 0};
    m.nodes.push_back(node);
  }
  tinygltf::Scene scene;
  scene.nodes = {0, 1, 2};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

// Bytes of every bufferView that no image uses (what the issue's tables
// count: "non-image bytes").
size_t NonImageBytes(const tinygltf::Model& m) {
  std::set<int> image_views;
  for (const tinygltf::Image& img : m.images) {
    if (img.bufferView >= 0) image_views.insert(img.bufferView);
  }
  size_t total = 0;
  for (size_t v = 0; v < m.bufferViews.size(); ++v) {
    if (!image_views.count(int(v))) total += m.bufferViews[v].byteLength;
  }
  return total;
}

// Four meshes whose primitives use the same accessors (one geometry,
// instanced under several names) are coded once: one stream, which every
// primitive refers to, and the output is smaller than the input.
TEST(Converter, SharedGeometryIsCodedOnce) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.emplace_back();
  const int n = 30;
  std::vector<float> pos, nrm, uv;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      const float fx = float(x) / n, fy = float(y) / n, z = 0.2f * std::sin(6 * fx) * std::cos(5 * fy);
      pos.insert(pos.end(), {fx, fy, z});
      nrm.insert(nrm.end(), {0.0f, 0.0f, 1.0f});
      uv.insert(uv.end(), {fx, fy});
    }
  }
  const size_t nv = pos.size() / 3;
  std::vector<uint16_t> idx;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const uint16_t a = uint16_t(y * (n + 1) + x), b = uint16_t(a + 1), c = uint16_t(a + n + 2), d = uint16_t(a + n + 1);
      idx.insert(idx.end(), {a, b, c, a, c, d});
    }
  }
  const int p = AddAccessor(&m, pos, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
  m.accessors[p].minValues = {0, 0, -0.2};
  m.accessors[p].maxValues = {1, 1, 0.2};
  const int no = AddAccessor(&m, nrm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, nv);
  const int t = AddAccessor(&m, uv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, nv);
  const int ia = AddAccessor(&m, idx, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, idx.size());
  tinygltf::Scene scene;
  for (int i = 0; i < 4; ++i) {
    tinygltf::Mesh mesh;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes = {{"POSITION", p}, {"NORMAL", no}, {"TEXCOORD_0", t}};
    prim.indices = ia;
    prim.material = -1;
    mesh.primitives = {prim};
    mesh.name = "copy " + std::to_string(i);
    m.meshes.push_back(mesh);
    tinygltf::Node node;
    node.mesh = i;
    node.translation = {double(2 * i), 0, 0};
    m.nodes.push_back(node);
    scene.nodes.push_back(i);
  }
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  // Through a file, as a user has it.
  const std::string dir = TempDir("instanced");
  std::vector<std::string> notes;
  ASSERT_TRUE(SaveGltf(m, dir + "/in.glb", &notes).ok());
  auto loaded = LoadGltf(dir + "/in.glb");
  ASSERT_TRUE(loaded.ok());
  TranscodeReport ref_report;
  auto reference = DecodeModel(loaded->model, &ref_report);
  ASSERT_TRUE(reference.ok());
  TranscodeReport report;
  auto encoded = EncodeModel(loaded->model, ModelEncodeOptions(), &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
  ASSERT_EQ(report.primitives.size(), 4u);
  std::set<int> views;
  for (size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("mesh " + std::to_string(i));
    EXPECT_TRUE(report.primitives[i].compressed);
    EXPECT_EQ(report.primitives[i].shares_stream, i > 0);
    const tinygltf::Primitive& prim = encoded->meshes[i].primitives[0];
    views.insert(prim.extensions.at(kExtensionName).Get("bufferView").Get<int>());
    EXPECT_EQ(prim.attributes, encoded->meshes[0].primitives[0].attributes) << "the same accessors";
  }
  EXPECT_EQ(views.size(), 1u) << "one stream";
  EXPECT_LT(NonImageBytes(*encoded), NonImageBytes(loaded->model));
  ASSERT_TRUE(SaveGltf(*encoded, dir + "/out.glb", &notes).ok());
  auto back = LoadGltf(dir + "/out.glb");
  ASSERT_TRUE(back.ok());
  TranscodeReport dec_report;
  auto decoded = DecodeModel(back->model, &dec_report);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  CompareModels(*reference, *decoded, report);
  ASSERT_TRUE(SaveGltf(*decoded, dir + "/decoded.glb", &notes).ok());
  ExpectOwnValidatorClean({dir + "/out.glb"});
  ExpectKhronosClean(dir + "/in.glb", {dir + "/out.glb", dir + "/decoded.glb"});
}

// At the default settings no asset of ../shared/gltf gets more non-image
// bytes: a primitive whose stream would not be smaller than the accessors
// it replaces stays as it was, and says so.
TEST(Converter, NoSharedAssetGrows) {
  const std::vector<std::string> assets = test::FilesWithExtensions(test::SharedDir() + "/gltf", {".gltf", ".glb"});
  if (assets.empty()) GTEST_SKIP() << "no glTF assets in " << test::SharedDir() << "/gltf";
  int checked = 0;
  for (const std::string& path : assets) {
    SCOPED_TRACE(path);
    auto loaded = LoadGltf(path);
    if (!loaded.ok()) continue;
    TranscodeReport report;
    auto encoded = EncodeModel(loaded->model, ModelEncodeOptions(), &report);
    ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
    std::printf("%-70s %8zu -> %8zu non-image bytes\n", path.c_str(), NonImageBytes(loaded->model),
                NonImageBytes(*encoded));
    EXPECT_LE(NonImageBytes(*encoded), NonImageBytes(loaded->model));
    for (const PrimitiveReport& p : report.primitives) {
      if (!p.compressed) {
        EXPECT_FALSE(p.note.empty()) << "mesh " << p.mesh << " primitive " << p.primitive;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Converter, UnusedVerticesAreRemovedAndSaid) {
  const std::string path = test::SharedDir() + "/meshes/stanford-bunny.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not available";
  const std::string dir = TempDir("unused");
  std::ostringstream log;
  EncodeJob job;
  job.input = path;
  job.output = dir + "/b.glb";
  ASSERT_TRUE(RunEncode(job, log).ok());
  EXPECT_NE(log.str().find("1113 vertices that no triangle uses were removed"), std::string::npos) << log.str();
  DecodeJob dj;
  dj.input = job.output;
  dj.output = dir + "/b.obj";
  ASSERT_TRUE(RunDecode(dj, log).ok());
  auto out = ReadMeshFile(dj.output);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->num_vertices(), 34834u);
  EXPECT_EQ(out->num_faces(), 69451u);
}

TEST(Converter, MorphTargetsSparseSharedStripsAndPoints) {
  const tinygltf::Model original = EverythingModel();
  TranscodeReport ref_report;
  auto reference = DecodeModel(original, &ref_report);
  ASSERT_TRUE(reference.ok()) << reference.status().ToString();
  TranscodeReport report;
  auto encoded = EncodeModel(original, ModelEncodeOptions(), &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
  ASSERT_EQ(report.primitives.size(), 4u);
  EXPECT_TRUE(report.primitives[0].compressed);
  EXPECT_TRUE(report.primitives[1].compressed);
  EXPECT_TRUE(report.primitives[2].compressed);
  EXPECT_NE(report.primitives[2].note.find("strip"), std::string::npos);
  EXPECT_TRUE(report.primitives[3].compressed) << "points without indices are a stream of vertices";
  EXPECT_EQ(report.primitives[3].faces, 0u);
  const std::string dir = TempDir("everything");
  std::vector<std::string> notes;
  ASSERT_TRUE(SaveGltf(*encoded, dir + "/e.glb", &notes).ok());
  auto back = LoadGltf(dir + "/e.glb");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  TranscodeReport dec_report;
  auto decoded = DecodeModel(back->model, &dec_report);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  CompareModels(*reference, *decoded, report);
  ASSERT_TRUE(SaveGltf(*decoded, dir + "/e_decoded.glb", &notes).ok());
  ExpectOwnValidatorClean({dir + "/e.glb"});
  ExpectCompleteReport({dir + "/e.glb"}, dir + "/e_decoded.glb");
  if (test::KhronosValidatorAvailable()) {
    for (const auto& [file, r] : test::RunKhronosValidator({dir + "/e.glb", dir + "/e_decoded.glb"})) {
      EXPECT_EQ(r.num_errors, 0) << file << ": " << (r.errors.empty() ? "" : *r.errors.begin());
    }
  } else if (test::KhronosValidatorRequired()) {
    FAIL() << "the Khronos glTF-Validator is required but not installed";
  }
}

// The GLB container is checked before tinygltf reads it (its reader trusts
// the chunk lengths; the fuzzer found it copying past the end): a chunk that
// runs past the end, a length beyond the file, a cut chunk header and a first
// chunk that is not JSON are errors that say so; bytes after the declared
// length are dropped.
TEST(Converter, GlbContainerIsCheckedFirst) {
  const std::string dir = test::SourceDir() + "/tests/fuzz_regressions";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".glb") continue;
    std::ifstream f(entry.path(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    auto r = LoadGltfFromBytes(bytes, "", entry.path().filename().string());
    ASSERT_FALSE(r.ok()) << entry.path();
    EXPECT_NE(r.status().message().find("GLB"), std::string::npos) << r.status().ToString();
    ++files;
  }
  EXPECT_GE(files, 1);
  // A valid GLB, then damaged.
  tinygltf::Model m = EverythingModel();
  const std::string path = TempDir("glb_container") + "/a.glb";
  std::vector<std::string> notes;
  ASSERT_TRUE(SaveGltf(m, path, &notes).ok());
  std::ifstream f(path, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(LoadGltfFromBytes(good, "", "a.glb").ok());
  ASSERT_TRUE(LoadGltfFromBytes(good + std::string(8, '\0'), "", "a.glb").ok()) << "bytes past the length are dropped";
  auto put = [](std::string s, size_t at, uint32_t v) {
    std::memcpy(&s[at], &v, 4);
    return s;
  };
  uint32_t json_length;
  std::memcpy(&json_length, good.data() + 12, 4);
  const size_t bin_header = 20 + json_length;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {put(good, 8, uint32_t(good.size() + 4)), "the file has"},
      {put(good, bin_header, uint32_t(good.size())), "runs past the end"},
      {put(good, 12, uint32_t(good.size())), "runs past the end"},
      {put(good, 16, 0x004E4942u), "not JSON"},
      {put(good, 4, 1), "version"},
      {good.substr(0, 16), "shorter than its header"},
      {put(good.substr(0, bin_header + 4), 8, uint32_t(bin_header + 4)), "cut short"},
  };
  for (const auto& [bytes, why] : bad) {
    auto r = LoadGltfFromBytes(bytes, "", "a.glb");
    ASSERT_FALSE(r.ok()) << why;
    EXPECT_NE(r.status().message().find(why), std::string::npos) << r.status().ToString();
  }
}

// EverythingModel with a 40-joint skeleton, a skin and a 240-key
// animation of rotations, translations, scales and morph weights.
tinygltf::Model AnimatedModel() {
  tinygltf::Model m = EverythingModel();
  const int joints = 40, keys = 240;
  std::vector<float> times, ibm, weights;
  for (int k = 0; k < keys; ++k) times.push_back(float(k) / 30.0f);
  tinygltf::Skin skin;
  for (int j = 0; j < joints; ++j) {
    tinygltf::Node node;
    node.name = "joint" + std::to_string(j);
    node.translation = {0, 0.5 * j, 0};
    if (j + 1 < joints) node.children = {int(m.nodes.size()) + 1};
    skin.joints.push_back(int(m.nodes.size()));
    m.nodes.push_back(node);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) ibm.push_back(r == c ? 1.0f : (c == 3 && r == 1 ? -0.5f * float(j) : 0.0f));
    }
  }
  // Column-major: the translation is in elements 12..14.
  for (int j = 0; j < joints; ++j) {
    float* e = &ibm[size_t(j) * 16];
    std::swap(e[7], e[13]);
  }
  m.scenes[0].nodes.push_back(skin.joints[0]);
  skin.inverseBindMatrices = AddAccessor(&m, ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, size_t(joints));
  m.skins.push_back(skin);

  const int time = AddAccessor(&m, times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, size_t(keys));
  m.accessors[time].minValues = {0};
  m.accessors[time].maxValues = {double(times.back())};
  tinygltf::Animation anim;
  auto channel = [&](int node, const std::string& path, const std::vector<float>& out, int type, size_t count) {
    tinygltf::AnimationSampler s;
    s.input = time;
    s.output = AddAccessor(&m, out, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count);
    s.interpolation = "LINEAR";
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel c;
    c.sampler = int(anim.samplers.size() - 1);
    c.target_node = node;
    c.target_path = path;
    anim.channels.push_back(c);
  };
  for (int j = 0; j < joints; ++j) {
    std::vector<float> q, t, sc;
    for (int k = 0; k < keys; ++k) {
      const double a = 0.5 * std::sin(0.05 * k + 0.3 * j);
      q.insert(q.end(), {float(std::sin(a / 2) * 0.6), 0.0f, float(std::sin(a / 2) * 0.8), float(std::cos(a / 2))});
      t.insert(t.end(), {float(0.1 * std::sin(0.07 * k + j)), float(0.5 * j), float(0.02 * k)});
      sc.insert(sc.end(), {1.0f, float(1 + 0.1 * std::sin(0.1 * k)), 1.0f});
    }
    channel(skin.joints[j], "rotation", q, TINYGLTF_TYPE_VEC4, size_t(keys));
    if (j % 2 == 0) channel(skin.joints[j], "translation", t, TINYGLTF_TYPE_VEC3, size_t(keys));
    if (j % 8 == 0) channel(skin.joints[j], "scale", sc, TINYGLTF_TYPE_VEC3, size_t(keys));
  }
  for (int k = 0; k < keys; ++k) weights.push_back(float(0.5 + 0.5 * std::sin(0.1 * k)));
  channel(0, "weights", weights, TINYGLTF_TYPE_SCALAR, size_t(keys));
  m.animations.push_back(anim);
  return m;
}

// Gives accessor `index` a view of its own with byteStride `stride`, the
// gaps between elements filled with junk.
void Restride(tinygltf::Model* m, int index, int stride) {
  const auto read = ReadAccessorBytes(*m, index);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const std::vector<uint8_t>& bytes = *read;
  tinygltf::Accessor& a = m->accessors[index];
  const size_t elem = bytes.size() / a.count;
  auto& buf = m->buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = size_t(stride) * (a.count - 1) + elem;
  v.byteStride = stride;
  for (size_t e = 0; e < a.count; ++e) {
    buf.insert(buf.end(), bytes.begin() + long(e * elem), bytes.begin() + long((e + 1) * elem));
    if (e + 1 < a.count) buf.insert(buf.end(), size_t(stride) - elem, 0xAB);
  }
  m->bufferViews.push_back(v);
  a.bufferView = int(m->bufferViews.size() - 1);
  a.byteOffset = 0;
}

// byteStride on the views of animation samplers, inverse bind matrices and
// indices is an error (the Khronos validator's *_WITH_BYTESTRIDE) only about
// layout: the output has the same values in views without it, and a note.
TEST(Converter, LayoutOnlyErrorsAreNotCarried) {
  tinygltf::Model original = AnimatedModel();
  Restride(&original, original.skins[0].inverseBindMatrices, 80);
  Restride(&original, original.animations[0].samplers[0].input, 8);
  Restride(&original, original.animations[0].samplers[0].output, 32);
  for (const ModelEncodeOptions& options : {ModelEncodeOptions(), [] {
         ModelEncodeOptions o;
         o.compress_animation = true;
         return o;
       }()}) {
    TranscodeReport report;
    auto encoded = EncodeModel(original, options, &report);
    ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
    const std::vector<int> accessors = {encoded->skins[0].inverseBindMatrices,
                                        encoded->animations[0].samplers[0].input,
                                        encoded->animations[0].samplers[0].output};
    for (int a : accessors) {
      const tinygltf::Accessor& acc = encoded->accessors[a];
      ASSERT_GE(acc.bufferView, 0);
      EXPECT_EQ(encoded->bufferViews[acc.bufferView].byteStride, 0) << "accessor " << a;
    }
    if (!options.compress_animation) {
      const std::vector<int> before = {original.skins[0].inverseBindMatrices, original.animations[0].samplers[0].input,
                                       original.animations[0].samplers[0].output};
      for (size_t k = 0; k < accessors.size(); ++k) {
        const auto got = ReadAccessorBytes(*encoded, accessors[k]), want = ReadAccessorBytes(original, before[k]);
        ASSERT_TRUE(got.ok() && want.ok()) << got.status().ToString() << want.status().ToString();
        EXPECT_EQ(*got, *want) << "accessor " << accessors[k];
      }
      EXPECT_TRUE(std::any_of(report.notes.begin(), report.notes.end(),
                              [](const std::string& n) { return n.find("without byteStride") != std::string::npos; }));
    }
    const std::string dir = TempDir(options.compress_animation ? "restride_meshopt" : "restride");
    std::vector<std::string> notes;
    ASSERT_TRUE(SaveGltf(original, dir + "/in.glb", &notes).ok());
    ASSERT_TRUE(SaveGltf(*encoded, dir + "/out.glb", &notes).ok());
    if (!test::KhronosValidatorAvailable()) {
      if (test::KhronosValidatorRequired()) FAIL() << "the Khronos glTF-Validator is required but not installed";
      continue;
    }
    const auto reports = test::RunKhronosValidator({dir + "/in.glb", dir + "/out.glb"});
    auto codes = [&](const std::string& f) {
      std::set<std::string> c;
      for (const std::string& e : reports.at(f).errors) c.insert(e.substr(0, e.find(' ')));
      return c;
    };
    EXPECT_TRUE(codes(dir + "/in.glb").count("SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE"));
    EXPECT_TRUE(codes(dir + "/in.glb").count("ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE"));
    EXPECT_EQ(codes(dir + "/out.glb"), std::set<std::string>{}) << "compress_animation " << options.compress_animation;
  }
  // A count whose byte size wraps is an error, not an overflow.
  tinygltf::Model hostile = original;
  hostile.accessors[hostile.animations[0].samplers[0].input].count = (size_t(1) << 62) + 1;
  TranscodeReport report;
  auto encoded = EncodeModel(hostile, ModelEncodeOptions(), &report);
  EXPECT_FALSE(encoded.ok());
}

// --compress-animation stores samplers and inverse bind matrices with
// EXT_meshopt_compression: key times, matrices and weights exactly,
// rotations within the quaternion filter's error, translations and scales
// within the exponential filter's; the file shrinks, both validators pass,
// and splinemesh reads it back.
TEST(Converter, CompressAnimationWithMeshopt) {
  const tinygltf::Model original = AnimatedModel();
  ModelEncodeOptions options;
  TranscodeReport plain_report;
  auto plain = EncodeModel(original, options, &plain_report);
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  options.compress_animation = true;
  TranscodeReport report;
  auto encoded = EncodeModel(original, options, &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
  // 40 rotations, 20 translations, 5 scales, 1 weights, the times, the matrices.
  EXPECT_EQ(report.animation.accessors, 68u);
  EXPECT_LT(report.animation.compressed_bytes * 2, report.animation.raw_bytes);
  auto stored = [](const tinygltf::Model& m) {
    size_t n = 0;
    for (const tinygltf::Buffer& b : m.buffers) n += b.data.size();
    return n;
  };
  EXPECT_LT(stored(*encoded) + report.animation.raw_bytes / 2, stored(*plain));

  const std::string dir = TempDir("animation");
  std::vector<std::string> notes;
  ASSERT_TRUE(SaveGltf(*encoded, dir + "/a.glb", &notes).ok());
  ASSERT_TRUE(SaveGltf(*encoded, dir + "/a.gltf", &notes).ok());
  for (const std::string file : {"/a.glb", "/a.gltf"}) {
    auto back = LoadGltf(dir + file);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_EQ(back->model.buffers.size(), 2u);
    EXPECT_TRUE(back->model.buffers[1].data.empty()) << "the fallback buffer has no data";
    TranscodeReport dec_report;
    auto decoded = DecodeModel(back->model, &dec_report);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_GT(dec_report.meshopt_views_decoded, 0);
    EXPECT_TRUE(std::find(decoded->extensionsUsed.begin(), decoded->extensionsUsed.end(), "EXT_meshopt_compression") ==
                decoded->extensionsUsed.end());
    // Every sampler and the skin, against the original.
    auto values = [](const tinygltf::Model& m, int a) {
      auto v = ReadAccessorFloats(m, a);
      EXPECT_TRUE(v.ok()) << v.status().ToString();
      return v.ok() ? *v : std::vector<float>();
    };
    EXPECT_EQ(values(*decoded, decoded->skins[0].inverseBindMatrices),
              values(original, original.skins[0].inverseBindMatrices));
    const tinygltf::Animation& a0 = original.animations[0];
    const tinygltf::Animation& a1 = decoded->animations[0];
    ASSERT_EQ(a0.samplers.size(), a1.samplers.size());
    double rotation = 0, translation = 0;
    for (size_t s = 0; s < a0.samplers.size(); ++s) {
      EXPECT_EQ(values(*decoded, a1.samplers[s].input), values(original, a0.samplers[s].input));
      const std::vector<float> want = values(original, a0.samplers[s].output);
      const std::vector<float> got = values(*decoded, a1.samplers[s].output);
      ASSERT_EQ(want.size(), got.size());
      const std::string& path = a0.channels[s].target_path;
      if (path == "weights") {
        EXPECT_EQ(got, want);
      } else if (path == "rotation") {
        for (size_t k = 0; k < want.size(); k += 4) {
          double dot = 0;
          for (int c = 0; c < 4; ++c) dot += double(want[k + c]) * got[k + c];
          const double sign = dot < 0 ? -1 : 1;
          for (int c = 0; c < 4; ++c) rotation = std::max(rotation, std::abs(want[k + c] - sign * got[k + c]));
        }
      } else {
        // The filter shares one exponent across each vector's components.
        for (size_t k = 0; k < want.size(); k += 3) {
          double scale = 0, err = 0;
          for (int c = 0; c < 3; ++c) {
            scale = std::max(scale, std::abs(double(want[k + c])));
            err = std::max(err, std::abs(double(want[k + c]) - got[k + c]));
          }
          // libmeshoptimizer 0.18 takes a zero component's exponent as 0,
          // so vectors with a zero are quantized as if their largest were 1.
          translation = std::max(translation, err / std::max(scale, 1.0));
        }
      }
    }
    // 12-bit quaternion components (one step is 1/(2^11 - 1) of 1/sqrt 2)
    // and 16-bit mantissas.
    EXPECT_GT(rotation, 0);
    EXPECT_LT(rotation, 1.0 / 2047);
    EXPECT_LT(translation, 1.0 / 32768);
  }
  ExpectOwnValidatorClean({dir + "/a.glb", dir + "/a.gltf"});
  {
    auto back = LoadGltf(dir + "/a.glb");
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    TranscodeReport r;
    auto decoded = DecodeModel(back->model, &r);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    ASSERT_TRUE(SaveGltf(*decoded, dir + "/a_decoded.glb", &notes).ok());
    ExpectCompleteReport({dir + "/a.glb", dir + "/a.gltf"}, dir + "/a_decoded.glb");
  }
  if (test::KhronosValidatorAvailable()) {
    for (const auto& [file, r] : test::RunKhronosValidator({dir + "/a.glb", dir + "/a.gltf"})) {
      EXPECT_EQ(r.num_errors, 0) << file << ": " << (r.errors.empty() ? "" : *r.errors.begin());
    }
  } else if (test::KhronosValidatorRequired()) {
    FAIL() << "the Khronos glTF-Validator is required but not installed";
  }
}

// Texture coordinate errors are reported in texels of the largest texture
// the material reads with that set (its size from the PNG header).
TEST(Converter, TexcoordErrorInTexels) {
  tinygltf::Model m = EverythingModel();
  // A PNG header: signature, IHDR length, "IHDR", width 64, height 32.
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                    0,    0,   0,   64,  0,    0,    0,    32,  8, 2, 0, 0,  0};
  tinygltf::Image img;
  img.image = png;
  img.mimeType = "image/png";
  m.images.push_back(img);
  tinygltf::Texture tex;
  tex.source = 0;
  m.textures.push_back(tex);
  tinygltf::Material mat;
  mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  m.materials.push_back(mat);
  for (auto& p : m.meshes[0].primitives) p.material = 0;
  TranscodeReport report;
  auto encoded = EncodeModel(m, ModelEncodeOptions(), &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
  const PrimitiveReport& p = report.primitives[0];
  bool found = false;
  for (size_t k = 0; k < p.attributes.size(); ++k) {
    if (p.attributes[k].first != "TEXCOORD_0") continue;
    found = true;
    const auto& e = p.attribute_errors[k];
    EXPECT_EQ(e.texture_width, 64);
    EXPECT_EQ(e.texture_height, 32);
    // 12 bits over a range of 1: half a step is 1/8190 of the texture.
    EXPECT_GT(e.texel_max, 0);
    EXPECT_LE(e.texel_max, 64.0 / 8190 * 1.001);
    EXPECT_LE(e.texel_mean, e.texel_max);
  }
  EXPECT_TRUE(found);
}

// Damaged EXT_meshopt_compression views fail with a message naming the
// view, never a crash or an allocation the data cannot back.
TEST(Converter, DamagedMeshoptViewsAreRefused) {
  ModelEncodeOptions options;
  options.compress_animation = true;
  TranscodeReport report;
  auto encoded = EncodeModel(AnimatedModel(), options, &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
  int view = -1;
  for (size_t i = 0; i < encoded->bufferViews.size() && view < 0; ++i) {
    if (encoded->bufferViews[i].extensions.count("EXT_meshopt_compression")) view = int(i);
  }
  ASSERT_GE(view, 0);
  auto damaged = [&](const char* key, int value) {
    tinygltf::Model m = *encoded;
    tinygltf::Value::Object e = m.bufferViews[view].extensions["EXT_meshopt_compression"].Get<tinygltf::Value::Object>();
    e[key] = tinygltf::Value(value);
    m.bufferViews[view].extensions["EXT_meshopt_compression"] = tinygltf::Value(e);
    if (std::string(key) == "count") m.bufferViews[view].byteLength = size_t(value) * 4;
    TranscodeReport r;
    auto d = DecodeModel(m, &r);
    EXPECT_FALSE(d.ok()) << key << " " << value;
    return d.ok() ? std::string() : d.status().message();
  };
  EXPECT_NE(damaged("count", 500000000).find("bufferView " + std::to_string(view)), std::string::npos);
  EXPECT_NE(damaged("byteStride", 6).find("count x byteStride"), std::string::npos);
  EXPECT_NE(damaged("byteLength", 1 << 30).find("outside buffer"), std::string::npos);
  EXPECT_NE(damaged("byteLength", 3).find("bufferView"), std::string::npos);
}

// A few samplers gain less than the JSON of a compressed view costs: they
// stay as they were, and the report says so.
TEST(Converter, CompressAnimationLeavesTinyDataAlone) {
  tinygltf::Model m = EverythingModel();
  const int time = AddAccessor(&m, std::vector<float>{0, 1}, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 2);
  m.accessors[time].minValues = {0};
  m.accessors[time].maxValues = {1};
  tinygltf::Animation anim;
  tinygltf::AnimationSampler s;
  s.input = time;
  s.output = AddAccessor(&m, std::vector<float>{0, 0, 0, 1, 0, 0}, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 2);
  anim.samplers.push_back(s);
  tinygltf::AnimationChannel c;
  c.sampler = 0;
  c.target_node = 0;
  c.target_path = "translation";
  anim.channels.push_back(c);
  m.animations.push_back(anim);
  ModelEncodeOptions options;
  options.compress_animation = true;
  TranscodeReport report;
  auto encoded = EncodeModel(m, options, &report);
  ASSERT_TRUE(encoded.ok()) << encoded.status().ToString();
  EXPECT_EQ(report.animation.accessors, 0u);
  ASSERT_EQ(report.animation.notes.size(), 1u);
  EXPECT_NE(report.animation.notes[0].find("too little data"), std::string::npos);
  EXPECT_TRUE(std::find(encoded->extensionsUsed.begin(), encoded->extensionsUsed.end(), "EXT_meshopt_compression") ==
              encoded->extensionsUsed.end());
}

// A mesh file without faces is a point cloud: a points primitive, every
// point compressed, valid glTF, and the points written back; a file
// without vertices is an error.
TEST(Converter, PointCloudFilesBecomePoints) {
  const std::string dir = TempDir("points");
  {
    std::ofstream f(dir + "/cloud.obj");
    for (int i = 0; i < 300; ++i) f << "v " << std::sin(0.1 * i) << " " << std::cos(0.13 * i) << " " << 0.01 * i << "\n";
  }
  std::ostringstream log;
  EncodeJob job;
  job.input = dir + "/cloud.obj";
  job.output = dir + "/cloud.glb";
  ASSERT_TRUE(RunEncode(job, log).ok()) << log.str();
  auto loaded = LoadGltf(job.output);
  ASSERT_TRUE(loaded.ok());
  const tinygltf::Primitive& p = loaded->model.meshes[0].primitives[0];
  EXPECT_EQ(p.mode, TINYGLTF_MODE_POINTS);
  EXPECT_LT(p.indices, 0);
  EXPECT_TRUE(p.extensions.count(kExtensionName));
  DecodeJob dj;
  dj.input = job.output;
  dj.output = dir + "/back.obj";
  ASSERT_TRUE(RunDecode(dj, log).ok());
  auto back = ReadMeshFile(dj.output);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->num_vertices(), 300u);
  EXPECT_EQ(back->num_faces(), 0u);
  ExpectKhronosClean(job.input, {job.output});
  ExpectOwnValidatorClean({job.output});
  dj.output = dir + "/back.glb";
  ASSERT_TRUE(RunDecode(dj, log).ok());
  ExpectCompleteReport({job.output}, dj.output);
  {
    std::ofstream f(dir + "/empty.obj");
    f << "# nothing\n";
  }
  job.input = dir + "/empty.obj";
  const Status st = RunEncode(job, log);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("no vertices"), std::string::npos) << st.ToString();
}

TEST(Converter, SharedMeshesThroughTheCommandLineLibrary) {
  const std::vector<std::string> meshes = test::SharedMeshes();
  if (meshes.empty()) GTEST_SKIP() << "no meshes in ../shared/meshes";
  const std::string dir = TempDir("meshes");
  std::vector<std::string> written;
  for (const std::string& path : meshes) {
    SCOPED_TRACE(path);
    const std::string stem = dir + "/" + fs::path(path).stem().string();
    std::ostringstream log;
    EncodeJob job;
    job.input = path;
    job.output = stem + ".glb";
    job.report = stem + ".json";
    job.keep_unused = true;  // so that the vertex count round-trips exactly
    ASSERT_TRUE(RunEncode(job, log).ok());
    DecodeJob dj;
    dj.input = stem + ".glb";
    for (const char* ext : {".obj", ".ply", "_decoded.glb"}) {
      dj.output = stem + ext;
      ASSERT_TRUE(RunDecode(dj, log).ok()) << ext;
    }
    // The mesh written back has the input's triangles and vertex count.
    auto in = ReadMeshFile(path);
    for (const char* ext : {".obj", ".ply"}) {
      auto out = ReadMeshFile(stem + ext);
      ASSERT_TRUE(out.ok()) << out.status().ToString();
      EXPECT_EQ(out->num_faces(), in->num_faces()) << ext;
      EXPECT_EQ(out->num_vertices(), in->num_vertices()) << ext;
      EXPECT_EQ(out->normals.empty(), in->normals.empty()) << ext;
      EXPECT_EQ(out->texcoords.empty(), in->texcoords.empty()) << ext;
    }
    written.push_back(stem + ".glb");
    written.push_back(stem + "_decoded.glb");
    ExpectOwnValidatorClean({stem + ".glb"});
  }
  if (!test::KhronosValidatorAvailable()) {
    if (test::KhronosValidatorRequired()) FAIL() << "the Khronos glTF-Validator is required but not installed";
    return;
  }
  const auto reports = test::RunKhronosValidator(written);
  for (const auto& [file, r] : reports) {
    EXPECT_EQ(r.num_errors, 0) << file << ": " << (r.errors.empty() ? "" : *r.errors.begin());
  }
  for (size_t i = 0; i + 1 < written.size(); i += 2) ExpectCompleteReport({written[i]}, written[i + 1]);
}


// An image whose bytes are not the format its mimeType or file extension
// says, or in no image format at all, gets a note when the file is read (the
// Khronos validator's IMAGE_MIME_TYPE_INVALID and IMAGE_UNRECOGNIZED_FORMAT
// warnings); a correct one gets none, and the bytes are carried unchanged.
TEST(Converter, ImageFormatsAreChecked) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("image_formats_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "PNG-BODY";
  const std::string jpeg = std::string("\xff\xd8\xff\xe0", 4) + "JPEG-BODY";
  std::ofstream(dir / "ok.png", std::ios::binary) << png;
  std::ofstream(dir / "fake.png", std::ios::binary) << jpeg;
  std::ofstream(dir / "noise.png", std::ios::binary) << "not an image at all";
  std::ofstream(dir / "scene.gltf")
      << R"({"asset":{"version":"2.0"},"images":[{"uri":"ok.png"},{"uri":"fake.png"},{"uri":"noise.png"},)"
      << R"({"uri":"data:image/png;base64,/9j/4EpQRUctQk9EWQ=="}]})";
  auto m = LoadGltf((dir / "scene.gltf").string());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  std::string all;
  for (const std::string& n : m->notes) all += n + "\n";
  EXPECT_EQ(all.find("'ok.png'"), std::string::npos) << all;
  EXPECT_NE(all.find("image 1 ('fake.png'): its bytes are image/jpeg, not the image/png its file extension says"),
            std::string::npos) << all;
  EXPECT_NE(all.find("image 2 ('noise.png'): its bytes are in no format"), std::string::npos) << all;
  EXPECT_NE(all.find("image 3: its bytes are image/jpeg, not the image/png its mimeType says"),
            std::string::npos) << all;
  ASSERT_EQ(m->model.images.size(), 4u);
  EXPECT_EQ(std::string(m->model.images[1].image.begin(), m->model.images[1].image.end()), jpeg) << "carried unchanged";
}

}  // namespace
}  // namespace splinemesh
