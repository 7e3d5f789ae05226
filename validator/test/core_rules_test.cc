// Copyright 2026 The splinemesh Authors. Licensed under the Apache License 2.0.
//
// The complete report (ValidateOptions::core_rules): the Khronos
// glTF-Validator checks the decoded copy and its messages come back with
// pointers into the original. Tests that run the Khronos validator skip when
// node or npm gltf-validator is missing, unless SPLINEMESH_REQUIRE_GLTF_VALIDATOR
// is set (as in CI).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "resources.h"
#include "test_assets.h"
#include "validate.h"

namespace splinemesh::validator {
namespace {

namespace fs = std::filesystem;
using namespace test;  // NOLINT: the test assets

// A 1 x 1 PNG.
const char kPngBase64[] =
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg==";

#define REQUIRE_KHRONOS()                                                                  \
  do {                                                                                     \
    if (!KhronosValidatorAvailable()) {                                                             \
      if (std::getenv("SPLINEMESH_REQUIRE_GLTF_VALIDATOR") != nullptr) FAIL() << "no node"; \
      GTEST_SKIP() << "node or npm gltf-validator missing";                                \
    }                                                                                      \
  } while (0)

ValidateOptions Core() {
  ValidateOptions o;
  o.write_timestamp = false;
  o.core_rules = true;
  o.khronos_validator = kKhronosValidatorDir;
  return o;
}

// An icosahedron whose stream carries a NORMAL of length 2 (a generic
// attribute, kept exactly), with a base colour texture but no TEXCOORD_0: two
// core errors that only the decoded data and the material show.
Asset CoreErrorsAsset() {
  Mesh mesh = Icosahedron();
  MeshAttribute n;
  n.kind = AttributeKind::kGeneric;
  n.components = 3;
  for (size_t v = 0; v < mesh.num_vertices(); ++v) {
    for (int k = 0; k < 3; ++k) n.values.push_back(k == 0 ? 2.0 : 0.0);
  }
  mesh.attributes.push_back(n);
  AssetOptions options;
  options.normals = false;
  Asset a = MakeAsset(mesh, options);
  Json& g = a.gltf;
  g["accessors"].push_back({{"componentType", 5126}, {"count", mesh.num_vertices()}, {"type", "VEC3"}});
  Json& prim = g["meshes"][0]["primitives"][0];
  prim["attributes"]["NORMAL"] = 2;
  prim["extensions"][kExtensionName]["attributes"]["NORMAL"] = 1;
  prim["material"] = 0;
  g["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  g["textures"] = {{{"source", 0}}};
  g["images"] = {{{"uri", std::string("data:image/png;base64,") + kPngBase64}}};
  return a;
}

bool Has(const ValidationReport& r, const std::string& code, const std::string& pointer_prefix) {
  for (const ValidationMessage& m : r.messages) {
    if (m.code == code && m.pointer && m.pointer->compare(0, pointer_prefix.size(), pointer_prefix) == 0) return true;
  }
  return false;
}

int Count(const ValidationReport& r, const std::string& code) {
  int n = 0;
  for (const ValidationMessage& m : r.messages) n += m.code == code;
  return n;
}

TEST(CoreRules, KhronosChecksTheDecodedDataAtTheOriginalsPointers) {
  REQUIRE_KHRONOS();
  const Asset a = CoreErrorsAsset();
  const std::vector<uint8_t> glb = ToGlb(a);
  // The extension's rules alone find nothing wrong.
  ValidateOptions own = Core();
  own.core_rules = false;
  const ValidationReport alone = ValidateBytes(glb.data(), glb.size(), "a.glb", "", own);
  EXPECT_EQ(alone.num_errors, 0) << ReportToText(alone);
  EXPECT_EQ(alone.core.state, CoreCheck::State::kNotRequested);

  for (const std::vector<uint8_t>& bytes : std::vector<std::vector<uint8_t>>{glb, ToGltf(a)}) {
    const ValidationReport r = ValidateBytes(bytes.data(), bytes.size(), "a", "", Core());
    ASSERT_EQ(r.core.state, CoreCheck::State::kChecked) << r.core.reason;
    EXPECT_TRUE(r.core.decoded_copy);
    EXPECT_FALSE(r.core.validator_version.empty());
    // The decoded normals, where the compressed primitive names them.
    EXPECT_TRUE(Has(r, "ACCESSOR_VECTOR3_NON_UNIT", "/meshes/0/primitives/0/attributes/NORMAL")) << ReportToText(r);
    EXPECT_TRUE(Has(r, "MESH_PRIMITIVE_TOO_FEW_TEXCOORDS", "/meshes/0/primitives/0")) << ReportToText(r);
    EXPECT_GE(r.num_errors, 2);
    // Nothing about the copy itself.
    EXPECT_EQ(Count(r, "UNSUPPORTED_EXTENSION"), 0) << ReportToText(r);
    EXPECT_FALSE(Has(r, "UNUSED_OBJECT", "/bufferViews/0")) << ReportToText(r);
    const size_t views = a.gltf["bufferViews"].size();
    for (const ValidationMessage& m : r.messages) {
      ASSERT_TRUE(m.pointer.has_value()) << m.code;
      EXPECT_NE(m.pointer->rfind("/bufferViews/" + std::to_string(views), 0), 0u) << m.code << " " << *m.pointer;
      EXPECT_NE(m.pointer->rfind("/buffers/1", 0), 0u) << m.code << " " << *m.pointer;
    }
    // Khronos's info joins ours.
    const Json j = Json::parse(ReportToJson(r));
    EXPECT_EQ(j["info"]["coreRules"]["checked"], true);
    EXPECT_EQ(j["info"]["totalVertexCount"], a.decoded.num_vertices());
    EXPECT_EQ(j["info"]["compressedPrimitivesCount"], 1);
  }
}

TEST(CoreRules, AValidAssetStaysValidAndKeepsItsFallback) {
  REQUIRE_KHRONOS();
  AssetOptions options;
  options.fallback = true;
  options.required = false;
  const Asset a = MakeAsset(Icosahedron(), options);
  const std::vector<uint8_t> glb = ToGlb(a);
  const ValidationReport r = ValidateBytes(glb.data(), glb.size(), "a.glb", "", Core());
  ASSERT_EQ(r.core.state, CoreCheck::State::kChecked) << r.core.reason;
  EXPECT_EQ(r.num_errors, 0) << ReportToText(r);
  EXPECT_EQ(r.num_warnings, 0) << ReportToText(r);
}

TEST(CoreRules, WithoutTheKhronosValidatorTheReportSaysSo) {
  const Asset a = CoreErrorsAsset();
  const std::vector<uint8_t> glb = ToGlb(a);
  ValidateOptions no_node = Core();
  no_node.node = "/nonexistent/node";
  ValidateOptions no_package = Core();
  no_package.khronos_validator = "/nonexistent";
  for (const ValidateOptions& o : {no_node, no_package}) {
    const ValidationReport r = ValidateBytes(glb.data(), glb.size(), "a.glb", "", o);
    EXPECT_EQ(r.core.state, CoreCheck::State::kNotChecked);
    EXPECT_FALSE(r.core.reason.empty());
    EXPECT_TRUE(Has(r, "CORE_RULES_NOT_CHECKED", ""));
    EXPECT_EQ(r.num_warnings, 1);
    EXPECT_EQ(r.num_errors, 0) << ReportToText(r);
    EXPECT_NE(ReportToText(r).find("NOT checked"), std::string::npos);
  }
}

TEST(CoreRules, ConfigurationAppliesToEveryMessage) {
  REQUIRE_KHRONOS();
  const Asset a = CoreErrorsAsset();
  const std::vector<uint8_t> glb = ToGlb(a);
  const ValidationReport all = ValidateBytes(glb.data(), glb.size(), "a.glb", "", Core());
  const int non_unit = Count(all, "ACCESSOR_VECTOR3_NON_UNIT");
  ASSERT_GT(non_unit, 0);

  ValidateOptions o = Core();
  o.ignored_issues = {"ACCESSOR_VECTOR3_NON_UNIT"};
  ValidationReport r = ValidateBytes(glb.data(), glb.size(), "a.glb", "", o);
  EXPECT_EQ(Count(r, "ACCESSOR_VECTOR3_NON_UNIT"), 0);
  EXPECT_EQ(r.num_errors, all.num_errors - non_unit);

  o = Core();
  o.only_issues = {"MESH_PRIMITIVE_TOO_FEW_TEXCOORDS"};
  r = ValidateBytes(glb.data(), glb.size(), "a.glb", "", o);
  ASSERT_FALSE(r.messages.empty());
  for (const ValidationMessage& m : r.messages) EXPECT_EQ(m.code, "MESH_PRIMITIVE_TOO_FEW_TEXCOORDS");

  o = Core();
  o.severity_overrides = {{"ACCESSOR_VECTOR3_NON_UNIT", Severity::kHint}};
  r = ValidateBytes(glb.data(), glb.size(), "a.glb", "", o);
  EXPECT_EQ(r.num_errors, all.num_errors - non_unit);
  EXPECT_EQ(r.num_hints, all.num_hints + non_unit);

  o = Core();
  o.max_issues = 1;
  r = ValidateBytes(glb.data(), glb.size(), "a.glb", "", o);
  EXPECT_EQ(r.messages.size(), 1u);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(r.num_errors, all.num_errors);
}

// The Khronos validator reads an image only inside the resource root.
TEST(CoreRules, ImagesAreReadOnlyInsideTheResourceRoot) {
  REQUIRE_KHRONOS();
  const fs::path dir = fs::temp_directory_path() / "splinemesh_core_rules_root";
  fs::remove_all(dir);
  fs::create_directories(dir / "scene");
  {
    std::vector<uint8_t> png;
    ASSERT_TRUE(DecodeBase64(kPngBase64, 0, &png));
    std::ofstream(dir / "shared.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size());
  }
  Asset a = CoreErrorsAsset();
  a.gltf["images"][0]["uri"] = "../shared.png";
  const std::vector<uint8_t> gltf = ToGltf(a);
  std::ofstream((dir / "scene" / "a.gltf").string(), std::ios::binary)
      .write(reinterpret_cast<const char*>(gltf.data()), gltf.size());

  Result<ValidationReport> r = ValidateFile((dir / "scene" / "a.gltf").string(), Core());
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->core.state, CoreCheck::State::kChecked) << r->core.reason;
  bool refused = false;
  for (const ValidationMessage& m : r->messages) {
    refused |= m.code == "IO_ERROR" && m.pointer == "/images/0/uri" &&
               m.message.find("resource root") != std::string::npos;
  }
  EXPECT_TRUE(refused) << ReportToText(*r);

  // Names with a space or an escape are the same files to both validators.
  for (const char* uri : {"../shared.png", "my image.png", "my%20image.png"}) {
    fs::copy_file(dir / "shared.png", dir / "scene" / "my image.png", fs::copy_options::overwrite_existing);
    Asset b = CoreErrorsAsset();
    b.gltf["images"][0]["uri"] = uri;
    const std::vector<uint8_t> text = ToGltf(b);
    std::ofstream((dir / "scene" / "b.gltf").string(), std::ios::binary)
        .write(reinterpret_cast<const char*>(text.data()), text.size());
    ValidateOptions o = Core();
    o.resource_root = dir.string();
    r = ValidateFile((dir / "scene" / "b.gltf").string(), o);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(Count(*r, "IO_ERROR"), 0) << uri << "\n" << ReportToText(*r);
  }

  ValidateOptions wide = Core();
  wide.resource_root = dir.string();
  r = ValidateFile((dir / "scene" / "a.gltf").string(), wide);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(Count(*r, "IO_ERROR"), 0) << ReportToText(*r);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace splinemesh::validator
